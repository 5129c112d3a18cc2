// Motor-side duty of a serial axis: the torque through a lossy gear, driving
// and back-driven, with the rotor's own inertia on the motor side; and the
// checks against a catalogue motor's curves, speed and brake.

#include "engine/dynamics/motor_duty.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/core/error.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using ::testing::HasSubstr;
constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;

SerialAxis geared(double ratio, double eta_d, double eta_b) {
  SerialAxis a;
  a.name = "test axis";
  a.gear_ratio = ratio;
  a.motor_inertia = 0.01;
  a.gear_inertia = 0.002;
  a.gear_efficiency = eta_d;
  a.gear_efficiency_back_driven = eta_b;
  return a;
}

// A load of inertia J_load accelerated at +alpha for 1 s, then braked at
// -alpha for 1 s: the axis torque is (J_load + N^2 J) alpha with the drive's
// reflected inertia, as the serial-chain dynamics give it.
struct Profile {
  std::vector<double> t, w, a, tau;
};
Profile accelerateThenBrake(const SerialAxis& axis, double j_load, double alpha) {
  Profile p;
  const double reflected = axis.gear_ratio * axis.gear_ratio * (axis.motor_inertia + axis.gear_inertia);
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 1e-3;
    const double a = t < 1.0 ? alpha : -alpha;
    p.t.push_back(t);
    p.a.push_back(a);
    p.w.push_back(t < 1.0 ? alpha * t : alpha * (2.0 - t));
    p.tau.push_back((j_load + reflected) * a);
  }
  return p;
}

TEST(MotorDuty, TheGearLosesOnTheWayOutAndOnTheWayBack) {
  const SerialAxis axis = geared(50.0, 0.9, 0.8);
  const double j_load = 300.0, alpha = 1.5, j = 0.012;
  const Profile p = accelerateThenBrake(axis, j_load, alpha);
  const MotorDuty d = motorDuty(axis, p.t, p.w, p.a, p.tau);
  // Accelerating: the motor drives the load through the gear (eta_d) and its own rotor.
  EXPECT_NEAR(d.torque[500], j * 50.0 * alpha + j_load * alpha / (50.0 * 0.9), 1e-9);
  // Braking while still turning forward: the load drives back through the gear (eta_b).
  EXPECT_NEAR(d.torque[1500], -j * 50.0 * alpha - j_load * alpha * 0.8 / 50.0, 1e-9);
  EXPECT_NEAR(d.speed[1000], 50.0 * alpha, 1e-9);
  EXPECT_NEAR(d.peak_speed, 50.0 * alpha, 1e-9);
  EXPECT_NEAR(d.peak_torque, j * 50.0 * alpha + j_load * alpha / (50.0 * 0.9), 1e-9);
  EXPECT_LT(d.peak_torque_time, 1.0);
  // RMS over the two halves and the mean of a triangle of speed.
  const double up = j * 50.0 * alpha + j_load * alpha / 45.0, down = j * 50.0 * alpha + j_load * alpha * 0.8 / 50.0;
  EXPECT_NEAR(d.rms_torque, std::sqrt(0.5 * (up * up + down * down)), 1e-3);
  EXPECT_NEAR(d.mean_speed, 0.5 * 50.0 * alpha, 1e-6);
  EXPECT_FALSE(d.held);
  EXPECT_FALSE(d.rated);  // no motor named
  // A lossless gear gives back what it takes.
  const MotorDuty ideal = motorDuty(geared(50.0, 1.0, 1.0), p.t, p.w, p.a, p.tau);
  EXPECT_NEAR(ideal.torque[500], -ideal.torque[1500], 1e-9);
}

MotorData motor() {
  MotorData m;
  m.name = "test motor";
  m.rated_torque = 20.0;
  m.peak_torque = 50.0;
  m.max_speed = 5000.0 * kRpm;
  m.brake_torque = 30.0;
  m.continuous = {{0.0, 20.0}, {3000.0 * kRpm, 20.0}, {5000.0 * kRpm, 12.0}};
  m.intermittent = {{0.0, 50.0}, {3000.0 * kRpm, 50.0}, {5000.0 * kRpm, 30.0}};
  return m;
}

TEST(MotorDuty, CurvesInterpolateAndEndAtTheirLastSpeed) {
  const MotorData m = motor();
  EXPECT_DOUBLE_EQ(curveTorque(m.intermittent, 1000.0 * kRpm), 50.0);
  EXPECT_NEAR(curveTorque(m.intermittent, 4000.0 * kRpm), 40.0, 1e-12);
  EXPECT_NEAR(curveTorque(m.intermittent, -4000.0 * kRpm), 40.0, 1e-12);  // four quadrants alike
  EXPECT_EQ(curveTorque(m.intermittent, 5001.0 * kRpm), 0.0);
}

TEST(MotorDuty, EachCheckFailsOnItsOwn) {
  SerialAxis axis = geared(1.0, 1.0, 1.0);
  axis.motor_inertia = axis.gear_inertia = 0.0;
  axis.motor = motor();
  // Constant speed and torque: the operating point is the whole duty.
  const auto duty = [&](double rpm, double torque) {
    const std::vector<double> t{0.0, 1.0}, w{rpm * kRpm, rpm * kRpm}, a{0.0, 0.0}, tau{torque, torque};
    return motorDuty(axis, t, w, a, tau);
  };
  const MotorDuty ok = duty(2000.0, 15.0);
  EXPECT_TRUE(ok.pass) << ok.verdict;
  EXPECT_NEAR(ok.intermittent_margin, 1.0 - 15.0 / 50.0, 1e-12);
  EXPECT_NEAR(ok.continuous_margin, 1.0 - 15.0 / 20.0, 1e-12);
  EXPECT_NEAR(ok.speed_margin, 1.0 - 2000.0 / 5000.0, 1e-12);
  EXPECT_THAT(ok.verdict, HasSubstr("pass: peak 15 N m"));
  // 45 N m at 4000 rpm: above the intermittent curve's 40 N m there.
  const MotorDuty peak = duty(4000.0, 45.0);
  EXPECT_FALSE(peak.pass);
  EXPECT_NEAR(peak.intermittent_margin, 1.0 - 45.0 / 40.0, 1e-12);
  EXPECT_THAT(peak.verdict, HasSubstr("fail: 45 N m at 4000 rpm (t = 0 s) above the intermittent curve's 40 N m"));
  // 25 N m at 1000 rpm: within the intermittent curve, not the continuous one.
  const MotorDuty heat = duty(1000.0, 25.0);
  EXPECT_FALSE(heat.pass);
  EXPECT_THAT(heat.verdict, HasSubstr("RMS 25 N m at a mean 1000 rpm above the continuous curve's 20 N m"));
  // Beyond the maximum speed nothing is available at all.
  EXPECT_FALSE(duty(5500.0, 1.0).pass);
  // Held (no speed): the brake must hold the largest torque.
  const MotorDuty held = duty(0.0, 35.0);
  EXPECT_TRUE(held.held);
  EXPECT_FALSE(held.pass);
  EXPECT_NEAR(held.brake_margin, 1.0 - 35.0 / 30.0, 1e-12);
  EXPECT_THAT(held.verdict, HasSubstr("holding 35 N m above the brake's 30 N m"));
  const MotorDuty holds = duty(0.0, 12.0);
  EXPECT_TRUE(holds.pass) << holds.verdict;
  EXPECT_THAT(holds.verdict, HasSubstr("holding 12 N m (margin 60 % to the brake)"));
}

TEST(MotorDuty, MismatchedSamplesAreInputErrors) {
  const SerialAxis axis = geared(10.0, 1.0, 1.0);
  const std::vector<double> t{0.0, 1.0}, one{0.0};
  EXPECT_THAT(test::errorOf([&] { motorDuty(axis, t, one, t, t); }), HasSubstr("expected equal counts"));
}

TEST(MotorDuty, TheProjectNamesTheMotorAndTheGearsEfficiencies) {
  nlohmann::json doc = test::exampleDocument("dlr_8dof.json");
  nlohmann::json& axis7 = doc["platform"]["serial_axes"][0];
  axis7["gear_efficiency"] = 0.9;
  axis7["motor"] = {{"name", "catalogue motor"},
                    {"rated_torque", 20.0},
                    {"peak_torque", 50.0},
                    {"max_speed_rpm", 5000.0},
                    {"intermittent_curve", {{0, 50}, {3000, 50}, {5000, 30}}}};
  const auto parse = [&] {
    return parseProject(doc, test::exampleProject("dlr_8dof.json").string(),
                        test::exampleProject("dlr_8dof.json").parent_path());
  };
  const Project p = parse();
  const SerialAxis& a = p.model.serial_axes[0];
  EXPECT_DOUBLE_EQ(a.gear_efficiency, 0.9);
  EXPECT_DOUBLE_EQ(a.gear_efficiency_back_driven, 0.9);  // the driving one unless given
  ASSERT_TRUE(a.motor.has_value());
  EXPECT_EQ(a.motor->name, "catalogue motor");
  EXPECT_NEAR(a.motor->intermittent[2].speed, 5000.0 * kRpm, 1e-9);
  // Without a continuous curve: the rated torque up to the maximum speed.
  ASSERT_EQ(a.motor->continuous.size(), 2u);
  EXPECT_DOUBLE_EQ(a.motor->continuous[1].torque, 20.0);
  axis7["motor"]["intermittent_curve"] = {{100, 50}, {3000, 50}};
  EXPECT_THAT(test::errorOf(parse), HasSubstr("/platform/serial_axes/0/motor/intermittent_curve/0/0"));
  axis7["motor"]["intermittent_curve"] = {{0, 50}, {3000, 50}, {2000, 40}};
  EXPECT_THAT(test::errorOf(parse), HasSubstr("speeds must increase"));
  axis7["motor"].erase("intermittent_curve");
  axis7["motor"]["peak_torque"] = 10.0;
  EXPECT_THAT(test::errorOf(parse), HasSubstr("below the rated torque"));
  axis7["motor"]["peak_torque"] = 50.0;
  axis7["gear_efficiency_back_driven"] = 1.2;
  EXPECT_THAT(test::errorOf(parse), HasSubstr("/platform/serial_axes/0/gear_efficiency_back_driven"));
}

}  // namespace
}  // namespace stewart
