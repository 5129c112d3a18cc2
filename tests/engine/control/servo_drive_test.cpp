#include "engine/control/servo_drive.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/error.hpp"

namespace stewart {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kDt = 1e-4;
// A light aluminium horn (5 g at 25 mm: m r^2 / 3).
constexpr double kHornInertia = 1.0e-6;

// One MG-995 on a pure inertia (horn + reflected rotor), integrated with
// semi-implicit Euler: rate += dt acc, angle += dt rate.
struct ServoOnInertia {
  HobbyServoParams params = mg995ServoParams();
  HobbyServoState state;
  double inertia = kHornInertia + hobbyServoReflectedInertia(params);
  double angle = 0.0;
  double rate = 0.0;
  long step_index = 0;
  HobbyServoOutput last;

  double time() const { return step_index * kDt; }
  void step(double pulse_us, double external_torque = 0.0) {
    last = hobbyServoStep(params, state, time(), pulse_us, angle, rate);
    rate += kDt * (last.torque_nm + external_torque) / inertia;
    angle += kDt * rate;
    ++step_index;
  }
  void run(double seconds, double pulse_us, double external_torque = 0.0) {
    const long steps = std::lround(seconds / kDt);
    for (long k = 0; k < steps; ++k) step(pulse_us, external_torque);
  }
  // At rest on the target of `pulse_us` (quantised as the servo will hold it).
  void restOn(double pulse_us) {
    angle = angleForPulse(params, quantisePulse(params, pulse_us)).value;
    rate = 0.0;
  }
};

double deadBandAngle(const HobbyServoParams& p) {
  return p.dead_band_us * p.travel_rad / (p.pulse_max_us - p.pulse_min_us);
}

// First root of f in [lo, hi] by bisection on a scan of `samples` intervals.
double firstRoot(const std::function<double(double)>& f, double lo, double hi, int samples = 20000) {
  double a = lo, fa = f(lo);
  for (int i = 1; i <= samples; ++i) {
    double b = lo + (hi - lo) * i / samples;
    const double fb = f(b);
    if ((fa <= 0.0) != (fb <= 0.0)) {
      for (int k = 0; k < 200; ++k) {
        const double m = 0.5 * (a + b), fm = f(m);
        if ((fa <= 0.0) == (fm <= 0.0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      return 0.5 * (a + b);
    }
    a = b;
    fa = fb;
  }
  return NAN;
}

TEST(HobbyServo, Mg995ParametersAreValid) {
  EXPECT_NO_THROW(validateHobbyServoParams(mg995ServoParams(), "servo"));
  const HobbyServoParams p = mg995ServoParams();
  EXPECT_NEAR(p.stall_torque_nm, 1.2748645, 1e-7);  // 13 kgf cm
  EXPECT_NEAR(p.no_load_speed_rad_s * 0.2, kPi / 3.0, 1e-12);
  EXPECT_NEAR(hobbyServoReflectedInertia(p), 8.0e-8 * 240.0 * 240.0, 1e-15);
}

// A 60 deg pulse step from rest: full duty while the error exceeds the
// proportional band (the speed rises as omega_0 (1 - exp(-t / tau)), tau = J
// omega_0 / T_stall), then the linear loop J e'' = -T_stall (e / band + e' /
// omega_0) closes the last band until the error is inside the dead band and
// the drive stops. Both phases have closed forms; the simulation must follow
// them, and the move must take about the datasheet's 0.2 s / 60 deg plus the
// acceleration lag tau and the time the proportional band takes.
TEST(HobbyServo, SixtyDegreeStepTakesTheDatasheetTimePlusTheAccelerationAndApproach) {
  ServoOnInertia s;
  const HobbyServoParams& p = s.params;
  const double from_pulse = pulseForAngle(p, -30.0 * kDeg).value;
  const double to_pulse = pulseForAngle(p, 30.0 * kDeg).value;
  s.restOn(from_pulse);
  const double start = s.angle;
  const double target = angleForPulse(p, quantisePulse(p, to_pulse)).value;
  const double distance = target - start;
  ASSERT_NEAR(distance, 60.0 * kDeg, 2.0 * p.pwm_resolution_us * p.travel_rad / 1000.0);

  const double w0 = p.no_load_speed_rad_s, ts = p.stall_torque_nm, band = p.proportional_band_rad;
  const double tau = s.inertia * w0 / ts;
  const double db = deadBandAngle(p);
  // Phase 1 (saturated): reach distance - band.
  auto travelled = [&](double t) { return w0 * (t - tau * (1.0 - std::exp(-t / tau))); };
  const double t1 = firstRoot([&](double t) { return travelled(t) - (distance - band); }, 0.0, 1.0);
  const double w1 = w0 * (1.0 - std::exp(-t1 / tau));
  // Phase 2 (linear, underdamped): e = exp(-a t / 2) (band cos wd t + c sin wd t).
  const double a = 1.0 / tau, b = ts / (s.inertia * band);
  ASSERT_GT(b, a * a / 4.0);
  const double wd = std::sqrt(b - a * a / 4.0);
  const double c = (-w1 + 0.5 * a * band) / wd;
  auto error = [&](double t) { return std::exp(-0.5 * a * t) * (band * std::cos(wd * t) + c * std::sin(wd * t)); };
  const double t2 = firstRoot([&](double t) { return error(t) - db; }, 0.0, 0.5);
  const double predicted = t1 + t2;

  double arrival = NAN, speed_at_tau = NAN, top_speed = 0.0;
  while (s.time() < 1.0 && std::isnan(arrival)) {
    const double t = s.time();
    s.step(to_pulse);
    top_speed = std::max(top_speed, s.rate);
    if (std::isnan(speed_at_tau) && t + kDt >= tau) speed_at_tau = s.rate;
    if (std::abs(target - s.angle) < db) arrival = s.time();
  }
  ASSERT_FALSE(std::isnan(arrival));
  // The acceleration phase: 1 - 1/e of the no-load speed after one tau.
  EXPECT_NEAR(speed_at_tau / w0, 1.0 - std::exp(-1.0), 0.01);
  EXPECT_LE(top_speed, w0);  // full duty cannot pass the no-load speed
  // Semi-implicit Euler at 1e-4 s follows the closed forms (0.2287 s) to a
  // few steps.
  EXPECT_NEAR(arrival, predicted, 5e-4);
  // About the datasheet's 0.2 s: never faster than the no-load speed allows;
  // the saturated phase lags the no-load motion by tau (19 ms), and the last
  // 10 deg take 43 ms instead of 32 ms: 0.229 s in all, 14 % over 0.2 s.
  EXPECT_NEAR(t1, (distance - band) / w0 + tau, 1e-5);  // + tau exp(-t1 / tau), 1e-6 s
  EXPECT_NEAR(tau, 0.0189, 1e-4);
  EXPECT_GT(arrival, (distance - db) / w0);
  EXPECT_GT(arrival, 0.2);
  EXPECT_LT(arrival, 0.24);
}

// Static balance outside the dead band: T_stall duty = load, duty = e / band.
TEST(HobbyServo, HoldingALoadSagsByTheProportionalBandTimesTheLoadOverStall) {
  for (double fraction : {0.2, 0.5, 0.9}) {
    ServoOnInertia s;
    s.restOn(1500.0);
    const double target = s.angle;
    const double load = -fraction * s.params.stall_torque_nm;
    s.run(2.0, 1500.0, load);
    EXPECT_NEAR(s.rate, 0.0, 1e-9) << fraction;
    EXPECT_NEAR(target - s.angle, fraction * s.params.proportional_band_rad, 1e-9) << fraction;
    EXPECT_NEAR(s.last.torque_nm, -load, 1e-9) << fraction;
    EXPECT_FALSE(s.last.in_dead_band);
  }
}

// Below T_stall (dead band / band) of load, no P-law balance exists outside
// the dead band, and inside it only the brake's speed-dependent torque acts:
// the shaft creeps out to the dead band's edge and is held there (the drive
// switches on just outside, with more torque than the load).
TEST(HobbyServo, ALoadBelowTheDeadBandTorqueSagsExactlyToTheDeadBandEdge) {
  ServoOnInertia s;
  const double db = deadBandAngle(s.params);
  const double edge_torque = s.params.stall_torque_nm * db / s.params.proportional_band_rad;
  s.restOn(1500.0);
  const double target = s.angle;
  const double load = -0.5 * edge_torque;
  // Inside the dead band at rest the servo gives nothing at all.
  s.step(1500.0, load);
  EXPECT_TRUE(s.last.in_dead_band);
  EXPECT_EQ(s.last.torque_nm, 0.0);
  s.run(3.0, 1500.0, load);
  double min_sag = 1.0, max_sag = 0.0, sag_sum = 0.0, torque_sum = 0.0;
  const int steps = 2000;
  for (int k = 0; k < steps; ++k) {
    s.step(1500.0, load);
    min_sag = std::min(min_sag, target - s.angle);
    max_sag = std::max(max_sag, target - s.angle);
    sag_sum += target - s.angle;
    torque_sum += s.last.torque_nm;
  }
  // The shaft chatters across the edge (the drive switches at it) by about
  // 2e-6 rad, 0.02 % of the dead band, at this integrator step.
  EXPECT_NEAR(sag_sum / steps, db, 1e-7);
  EXPECT_NEAR(min_sag, db, 5e-6);
  EXPECT_NEAR(max_sag, db, 5e-6);
  // On average the servo's torque balances the load.
  EXPECT_NEAR(torque_sum / steps, -load, 0.02 * edge_torque);
}

TEST(HobbyServo, APulseChangeBelowTheDeadBandDoesNotMoveAServoAtRest) {
  ServoOnInertia s;
  const double tick = s.params.pwm_resolution_us;
  ASSERT_LT(tick, s.params.dead_band_us);
  ASSERT_GT(2.0 * tick, s.params.dead_band_us);
  const double p0 = quantisePulse(s.params, 1500.0);
  s.restOn(p0);
  const double start = s.angle;
  // One PCA9685 tick (4.88 us) is inside the 5 us dead band: nothing moves.
  s.run(0.5, p0 + tick);
  EXPECT_EQ(s.last.held_pulse_us, quantisePulse(s.params, p0 + tick));
  EXPECT_TRUE(s.last.in_dead_band);
  EXPECT_EQ(s.angle, start);
  EXPECT_EQ(s.rate, 0.0);
  // Two ticks (9.77 us) are outside it: the servo moves towards the new
  // target and stops inside the dead band of it.
  s.run(0.5, p0 + 2.0 * tick);
  const double new_target = angleForPulse(s.params, p0 + 2.0 * tick).value;
  EXPECT_GT(s.angle - start, 0.5 * (new_target - start));
  EXPECT_TRUE(s.last.in_dead_band);
  EXPECT_LT(std::abs(s.last.pulse_error_us), s.params.dead_band_us);
  EXPECT_NEAR(s.rate, 0.0, 1e-6);
}

TEST(HobbyServo, PulsesAreMultiplesOfThePwmResolutionInsideTheRange) {
  const HobbyServoParams p = mg995ServoParams();
  const double res = p.pwm_resolution_us;
  for (double command = 900.0; command <= 2100.0; command += 0.37) {
    const double q = quantisePulse(p, command);
    EXPECT_NEAR(q / res, std::round(q / res), 1e-9) << command;
    EXPECT_GE(q, p.pulse_min_us);
    EXPECT_LE(q, p.pulse_max_us);
    const double inside = std::clamp(command, p.pulse_min_us, p.pulse_max_us);
    // The nearest tick, or the last tick inside the range when the nearest
    // one lies outside it.
    const double nearest = std::round(inside / res) * res;
    const bool nearest_inside = nearest >= p.pulse_min_us && nearest <= p.pulse_max_us;
    EXPECT_LE(std::abs(q - inside), nearest_inside ? res / 2.0 + 1e-9 : res) << command;
    if (nearest_inside) {
      EXPECT_NEAR(q, nearest, 1e-9) << command;
    }
  }
  HobbyServoParams exact = p;
  exact.pwm_resolution_us = 0.0;
  EXPECT_EQ(quantisePulse(exact, 1234.567), 1234.567);
}

TEST(HobbyServo, ThePulseIsHeldOverTheFrameAndSampledAtItsBoundary) {
  const HobbyServoParams p = mg995ServoParams();
  HobbyServoState state;
  const double angle = 0.0;
  HobbyServoOutput out = hobbyServoStep(p, state, 0.0, 1500.0, angle, 0.0);
  const double first = quantisePulse(p, 1500.0);
  EXPECT_EQ(out.held_pulse_us, first);
  // Changed mid-frame (twice): still the first frame's pulse.
  for (int k = 1; k < 200; ++k) {
    out = hobbyServoStep(p, state, k * kDt, k < 130 ? 1600.0 : 1700.0, angle, 0.0);
    ASSERT_EQ(out.held_pulse_us, first) << k;
  }
  // At t = 20 ms the command of that moment is sampled.
  out = hobbyServoStep(p, state, 200 * kDt, 1700.0, angle, 0.0);
  EXPECT_EQ(out.held_pulse_us, quantisePulse(p, 1700.0));
  out = hobbyServoStep(p, state, 201 * kDt, 1200.0, angle, 0.0);
  EXPECT_EQ(out.held_pulse_us, quantisePulse(p, 1700.0));
  EXPECT_NEAR(out.target_angle_rad, angleForPulse(p, quantisePulse(p, 1700.0)).value, 1e-15);
  // Calls less often than a frame still land on the frame grid (t = 0.06 s
  // starts the frame [0.06, 0.08)).
  out = hobbyServoStep(p, state, 0.065, 1800.0, angle, 0.0);
  EXPECT_EQ(out.held_pulse_us, quantisePulse(p, 1800.0));
  out = hobbyServoStep(p, state, 0.0799, 1300.0, angle, 0.0);
  EXPECT_EQ(out.held_pulse_us, quantisePulse(p, 1800.0));
  out = hobbyServoStep(p, state, 0.08, 1300.0, angle, 0.0);
  EXPECT_EQ(out.held_pulse_us, quantisePulse(p, 1300.0));
}

TEST(HobbyServo, OutOfRangePulsesAndAnglesAreClampedAndFlagged) {
  const HobbyServoParams p = mg995ServoParams();
  const ServoConversion high = angleForPulse(p, 2500.0);
  EXPECT_TRUE(high.clamped);
  EXPECT_NEAR(high.value, kPi / 4.0, 1e-15);
  const ServoConversion low = pulseForAngle(p, -kPi);
  EXPECT_TRUE(low.clamped);
  EXPECT_EQ(low.value, 1000.0);
  const ServoConversion mid = pulseForAngle(p, 30.0 * kDeg);
  EXPECT_FALSE(mid.clamped);
  EXPECT_NEAR(mid.value, 1500.0 + 1000.0 / 3.0, 1e-9);
  EXPECT_NEAR(angleForPulse(p, mid.value).value, 30.0 * kDeg, 1e-15);
  // A reversed servo with a zero offset: the same pulse, the mirrored angle.
  HobbyServoParams mirrored = p;
  mirrored.direction = -1;
  mirrored.neutral_angle_rad = 0.5;
  EXPECT_NEAR(angleForPulse(mirrored, 1750.0).value, 0.5 - kPi / 8.0, 1e-15);
  // In the step: held at the highest tick inside the range, flagged.
  HobbyServoState state;
  const HobbyServoOutput out = hobbyServoStep(p, state, 0.0, 2500.0, 0.0, 0.0);
  EXPECT_TRUE(out.pulse_clamped);
  EXPECT_NEAR(out.held_pulse_us, 409.0 * p.pwm_resolution_us, 1e-9);
  EXPECT_LE(out.held_pulse_us, p.pulse_max_us);
}

TEST(HobbyServo, TorqueStaysWithinStallAndVanishesAtNoLoadSpeedWithFullDuty) {
  const HobbyServoParams p = mg995ServoParams();
  const double w0 = p.no_load_speed_rad_s, ts = p.stall_torque_nm;
  for (double angle = -0.6; angle <= 0.6; angle += 0.01) {
    for (double rate = -2.0 * w0; rate <= 2.0 * w0; rate += 0.1 * w0) {
      HobbyServoState state;
      const HobbyServoOutput out = hobbyServoStep(p, state, 0.0, 1500.0, angle, rate);
      ASSERT_LE(std::abs(out.torque_nm), ts) << angle << " " << rate;
      ASSERT_LE(std::abs(out.duty), 1.0);
    }
  }
  HobbyServoState state;
  // Full duty (error 30 deg, far beyond the band) at the no-load speed: 0.
  HobbyServoOutput out = hobbyServoStep(p, state, 0.0, 1500.0, -30.0 * kDeg, w0);
  EXPECT_EQ(out.duty, 1.0);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.torque_nm, 0.0);
  // Stalled: the stall torque. Driven backwards at full duty: clipped to it.
  out = hobbyServoStep(p, state, 0.0, 1500.0, -30.0 * kDeg, 0.0);
  EXPECT_EQ(out.torque_nm, ts);
  out = hobbyServoStep(p, state, 0.0, 1500.0, -30.0 * kDeg, -w0);
  EXPECT_EQ(out.torque_nm, ts);
  // In the dead band the bridge brakes: -T_stall omega / omega_0.
  const double on_target = angleForPulse(p, quantisePulse(p, 1500.0)).value;
  out = hobbyServoStep(p, state, 0.0, 1500.0, on_target, 0.25 * w0);
  EXPECT_TRUE(out.in_dead_band);
  EXPECT_EQ(out.duty, 0.0);
  EXPECT_NEAR(out.torque_nm, -0.25 * ts, 1e-15);
  // In the proportional range: T_stall (e / band - omega / omega_0).
  out = hobbyServoStep(p, state, 0.0, 1500.0, on_target - 4.0 * kDeg, 0.1 * w0);
  EXPECT_FALSE(out.saturated);
  EXPECT_NEAR(out.torque_nm, ts * (4.0 * kDeg / p.proportional_band_rad - 0.1), 1e-12);
}

// Exception message of f(), or "" if it does not throw InputError.
std::string inputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(HobbyServo, ValidationNamesTheParameterItsValueAndTheExpectation) {
  const HobbyServoParams good = mg995ServoParams();
  auto check = [&](const std::function<void(HobbyServoParams&)>& spoil, const std::string& field,
                   const std::string& value) {
    HobbyServoParams p = good;
    spoil(p);
    const std::string message = inputErrorOf([&] { validateHobbyServoParams(p, "/platform/servo"); });
    EXPECT_NE(message.find("/platform/servo/" + field + ": " + value + ", expected"), std::string::npos) << message;
  };
  check([](HobbyServoParams& p) { p.pulse_max_us = 900.0; }, "pulse_max_us", "900");
  check([](HobbyServoParams& p) { p.stall_torque_nm = 0.0; }, "stall_torque_nm", "0");
  check([](HobbyServoParams& p) { p.stall_torque_nm = -1.0; }, "stall_torque_nm", "-1");
  check([](HobbyServoParams& p) { p.dead_band_us = -2.0; }, "dead_band_us", "-2");
  check([](HobbyServoParams& p) { p.pulse_neutral_us = 2000.0; }, "pulse_neutral_us", "2000");
  check([](HobbyServoParams& p) { p.direction = 0; }, "direction", "0");
  check([](HobbyServoParams& p) { p.no_load_speed_rad_s = NAN; }, "no_load_speed_rad_s", "nan");
  check([](HobbyServoParams& p) { p.proportional_band_rad = 0.0; }, "proportional_band_rad", "0");
  check([](HobbyServoParams& p) { p.frame_period_s = 0.0; }, "frame_period_s", "0");
  check([](HobbyServoParams& p) { p.pwm_resolution_us = 1000.0; }, "pwm_resolution_us", "1000");
}

TEST(ElectricCylinder, ForceIsEfficiencyTimesTwoPiKtIOverLead) {
  const ElectricCylinderParams p = rexrothEmc100Params();
  EXPECT_NO_THROW(validateElectricCylinderParams(p, "cylinder"));
  // Driving (torque and motion the same way) and at standstill.
  for (double rate : {0.0, 0.3, -0.3}) {
    const double current = rate < 0.0 ? -12.5 : 12.5;
    const CylinderOutput out = electricCylinderForce(p, current, rate);
    EXPECT_NEAR(out.force_n, 0.9 * 2.0 * kPi * 2.1 * current / 0.020, 1e-9) << rate;
    EXPECT_EQ(out.current_a, current);
    EXPECT_NEAR(out.motor_torque_nm, 2.1 * current, 1e-12);
    EXPECT_NEAR(out.motor_speed_rad_s, 2.0 * kPi * rate / 0.020, 1e-12);
    EXPECT_FALSE(out.saturated);
    EXPECT_FALSE(out.back_driven);
  }
  // Back-driven (the leg pushes the motor backwards): through eta'.
  const CylinderOutput back = electricCylinderForce(p, 12.5, -0.3);
  EXPECT_TRUE(back.back_driven);
  EXPECT_NEAR(back.force_n, 2.0 * kPi * 2.1 * 12.5 / (0.89 * 0.020), 1e-9);
}

TEST(ElectricCylinder, CurrentIsLimitedToThePeak) {
  const ElectricCylinderParams p = rexrothEmc100Params();
  // Hand computation: 0.9 x 2 pi x 2.1 N m/A x 48 A / 0.02 m = 28,500.5 N,
  // just under the EMC-100 40x20's Fmax of 29 kN.
  EXPECT_NEAR(cylinderPeakForce(p), 28500.53, 0.01);
  for (double command : {60.0, -300.0}) {
    const CylinderOutput out = electricCylinderForce(p, command, 0.0);
    EXPECT_TRUE(out.saturated);
    EXPECT_FALSE(out.speed_limited);
    EXPECT_EQ(out.current_a, std::copysign(48.0, command));
    EXPECT_NEAR(out.force_n, std::copysign(cylinderPeakForce(p), command), 1e-9);
  }
}

TEST(ElectricCylinder, ReflectedMassOfTheCataloguePart) {
  // Hand computation: J_screw = pi 7850 (0.04)^4 0.95 / 32 = 1.8743e-3 kg m^2,
  // J = 5.0e-3 + 1.8743e-3 = 6.8743e-3 kg m^2, (2 pi / 0.02 m)^2 = 98,696 /m^2,
  // m = 678.46 kg: ten times the leg's own 65 kg.
  const ElectricCylinderParams p = rexrothEmc100Params();
  EXPECT_NEAR(p.screw_inertia_kgm2, 1.8743e-3, 1e-7);
  EXPECT_NEAR(cylinderReflectedMass(p), 678.46, 0.01);
  // Accelerating it at the hexapod's 6 m/s^2 takes 4.1 kN of the 28.5 kN.
  EXPECT_NEAR(6.0 * cylinderReflectedMass(p), 4070.8, 0.1);
}

TEST(ElectricCylinder, MotoringCurrentIsCutAtTheSpeedLimitBrakingIsNot) {
  const ElectricCylinderParams p = rexrothEmc100Params();
  EXPECT_NEAR(cylinderMaxLegSpeed(p), 0.73, 1e-12);  // the catalogue's v_max
  const double v_max = cylinderMaxLegSpeed(p);
  const double band_speed = p.lead_m * p.speed_limit_band_rad_s / (2.0 * kPi);  // 36.5 mm/s
  // Below the band: untouched, at the hexapod's 0.6 m/s too.
  CylinderOutput out = electricCylinderForce(p, 40.0, 0.6);
  EXPECT_EQ(out.current_a, 40.0);
  EXPECT_FALSE(out.speed_limited);
  // Half way into the band: half the peak current left for motoring.
  out = electricCylinderForce(p, 48.0, v_max - 0.5 * band_speed);
  EXPECT_NEAR(out.current_a, 24.0, 1e-9);
  EXPECT_TRUE(out.speed_limited);
  EXPECT_TRUE(out.saturated);
  // At and beyond the limit, in both directions: no motoring force.
  for (double rate : {v_max, -v_max, 1.2 * v_max}) {
    out = electricCylinderForce(p, std::copysign(30.0, rate), rate);
    EXPECT_EQ(out.current_a, 0.0) << rate;
    EXPECT_EQ(out.force_n, 0.0) << rate;
    EXPECT_TRUE(out.speed_limited) << rate;
    // Braking current passes in full (back-driven force).
    out = electricCylinderForce(p, -std::copysign(30.0, rate), rate);
    EXPECT_EQ(out.current_a, -std::copysign(30.0, rate)) << rate;
    EXPECT_FALSE(out.speed_limited) << rate;
    EXPECT_TRUE(out.back_driven) << rate;
  }
  // A hard cut when the band is 0.
  ElectricCylinderParams hard = p;
  hard.speed_limit_band_rad_s = 0.0;
  EXPECT_EQ(electricCylinderForce(hard, 48.0, 0.999 * v_max).current_a, 48.0);
  EXPECT_EQ(electricCylinderForce(hard, 48.0, v_max).current_a, 0.0);
}

TEST(ElectricCylinder, ValidationNamesTheParameterItsValueAndTheExpectation) {
  const ElectricCylinderParams good = rexrothEmc100Params();
  auto check = [&](const std::function<void(ElectricCylinderParams&)>& spoil, const std::string& field,
                   const std::string& value) {
    ElectricCylinderParams p = good;
    spoil(p);
    const std::string message = inputErrorOf([&] { validateElectricCylinderParams(p, "/platform/cylinder"); });
    EXPECT_NE(message.find("/platform/cylinder/" + field + ": " + value + ", expected"), std::string::npos) << message;
  };
  check([](ElectricCylinderParams& p) { p.lead_m = 0.0; }, "lead_m", "0");
  check([](ElectricCylinderParams& p) { p.efficiency = 1.2; }, "efficiency", "1.2");
  check([](ElectricCylinderParams& p) { p.backdrive_efficiency = -0.5; }, "backdrive_efficiency", "-0.5");
  check([](ElectricCylinderParams& p) { p.max_current_a = 0.0; }, "max_current_a", "0");
  check([](ElectricCylinderParams& p) { p.torque_constant_nm_per_a = -2.0; }, "torque_constant_nm_per_a", "-2");
  check([](ElectricCylinderParams& p) { p.rotor_inertia_kgm2 = -1e-3; }, "rotor_inertia_kgm2", "-0.001");
  check([](ElectricCylinderParams& p) { p.max_motor_speed_rad_s = INFINITY; }, "max_motor_speed_rad_s", "inf");
  check([](ElectricCylinderParams& p) { p.speed_limit_band_rad_s = 500.0; }, "speed_limit_band_rad_s", "500");
}

// The sizing duty inverts the drive model: the motor torque it asks for a
// force at a leg rate, fed to electricCylinderForce as a current, gives that
// force back, driving and back-driven; the rotating parts add J 2 pi a / L.
TEST(CylinderDuty, TorqueIsWhatTheDriveModelNeedsForTheForce) {
  const ElectricCylinderParams p = rexrothEmc100Params();
  const double kt = p.torque_constant_nm_per_a;
  for (const auto& [force, rate] : {std::pair{9000.0, 0.4}, std::pair{9000.0, -0.4}, std::pair{-5000.0, 0.2}}) {
    const std::vector<double> t{0.0, 1.0}, v{rate, rate}, a{0.0, 0.0}, f{force, force};
    const CylinderDuty d = cylinderDuty(p, t, v, a, f);
    const double torque = std::copysign(d.peak_torque, force);  // the force's sign, through the screw
    const CylinderOutput out = electricCylinderForce(p, torque / kt, rate);
    EXPECT_NEAR(out.force_n, force, 1e-6 * std::abs(force)) << force << " N at " << rate << " m/s";
    EXPECT_EQ(out.back_driven, force * rate < 0.0);
    EXPECT_NEAR(d.rms_torque, d.peak_torque, 1e-12);  // constant over the motion
    EXPECT_NEAR(d.peak_speed, 2.0 * kPi * std::abs(rate) / p.lead_m, 1e-9);
    EXPECT_NEAR(d.torque_margin, 1.0 - d.peak_torque / (kt * p.max_current_a), 1e-12);
  }
  // No force: the rotor and screw alone, J (2 pi / L) a.
  const std::vector<double> t{0.0, 0.5, 1.0}, v{0.0, 0.0, 0.0}, a{0.0, 6.0, 0.0}, f{0.0, 0.0, 0.0};
  const CylinderDuty d = cylinderDuty(p, t, v, a, f);
  EXPECT_NEAR(d.peak_torque, (p.rotor_inertia_kgm2 + p.screw_inertia_kgm2) * 2.0 * kPi / p.lead_m * 6.0, 1e-9);
  EXPECT_DOUBLE_EQ(d.peak_torque_time, 0.5);
  EXPECT_THROW(cylinderDuty(p, std::vector<double>{0.0}, v, a, f), InputError);
}

}  // namespace
}  // namespace stewart
