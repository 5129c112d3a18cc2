#include "engine/simulation/tracking_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/engine/test_models.hpp"

namespace stewart {
namespace {

// A synthetic two-actuator run on [0, 1] s at 1 kHz with known errors:
// actuator 0 lags by a constant 1 mm, actuator 1 has a sine error of
// amplitude 2 mm; efforts and power are constant or sinusoidal.
SimulationResult syntheticRun() {
  SimulationResult run;
  const int samples = 1001;
  run.time.resize(samples);
  auto matrix = [&] { return Eigen::MatrixXd::Zero(samples, 2).eval(); };
  run.commanded_position = run.actual_position = run.commanded_velocity = run.actual_velocity = matrix();
  run.feedforward = run.command = run.effort = run.motor_speed = run.motor_torque = run.power = matrix();
  run.saturated = Eigen::MatrixXi::Zero(samples, 2);
  for (int k = 0; k < samples; ++k) {
    const double t = k * 1e-3;
    run.time[k] = t;
    const double w = 2.0 * std::numbers::pi;
    run.commanded_position(k, 0) = 0.1 * t;
    run.actual_position(k, 0) = 0.1 * t - 0.001;
    run.commanded_position(k, 1) = 0.0;
    run.actual_position(k, 1) = -0.002 * std::sin(w * t);
    run.commanded_velocity(k, 0) = run.actual_velocity(k, 0) = 0.1;
    run.effort(k, 0) = 100.0;
    run.effort(k, 1) = 50.0 * std::sin(w * t);
    run.motor_torque(k, 0) = run.effort(k, 0);
    run.motor_torque(k, 1) = run.effort(k, 1);
    run.motor_speed(k, 0) = 0.1;
    run.power(k, 0) = 10.0;
    run.saturated(k, 1) = t >= 0.75 ? 1 : 0;
    Pose commanded = Pose::Zero(), actual = Pose::Zero();
    commanded[kZ] = 0.01 * std::sin(w * t);
    actual[kZ] = 0.009 * std::sin(w * t);  // 90 % amplitude: R^2 = 1 - 0.01 = 0.99
    commanded[kX] = 0.001 * t;
    actual[kX] = 0.001 * t;
    run.commanded_pose.push_back(commanded);
    run.actual_pose.push_back(actual);
  }
  return run;
}

TEST(TrackingMetrics, KnownErrorsGiveTheirRmsMaxAndIntegrals) {
  const Model model = test::rss6();
  const TrackingMetrics m = trackingMetrics(model, syntheticRun());
  // Constant 1 mm error over 1 s: RMS = max = 1 mm, ISE = 1e-6 m^2 s (trapezoid exact).
  EXPECT_NEAR(m.position_error[0].rms, 1e-3, 1e-12);
  EXPECT_NEAR(m.position_error[0].max_abs, 1e-3, 1e-12);
  EXPECT_NEAR(m.position_error[0].ise, 1e-6, 1e-15);
  // Sine of amplitude 2 mm over one period: RMS = 2/sqrt(2) mm, ISE = (2e-3)^2 / 2;
  // the trapezoid over 1000 steps is exact to ~1e-9 relative for a full period.
  EXPECT_NEAR(m.position_error[1].rms, 2e-3 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.position_error[1].max_abs, 2e-3, 1e-8);
  EXPECT_NEAR(m.moe_effort[0], 1e4, 1e-6);
  EXPECT_NEAR(m.moe_effort[1], 2500.0 / 2.0, 1e-6);
  EXPECT_NEAR(m.peak_effort[1], 50.0, 1e-4);
  EXPECT_NEAR(m.moe_power[0], 100.0, 1e-9);
  EXPECT_NEAR(m.peak_power[0], 10.0, 1e-12);
  EXPECT_NEAR(m.saturated_fraction[1], 251.0 / 1001.0, 1e-12);
  EXPECT_NEAR(m.pose_r_squared[kZ], 0.99, 1e-9);
  EXPECT_NEAR(m.pose_r_squared[kX], 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(m.pose_r_squared[kYaw]));  // the command does not move
  EXPECT_NEAR(m.pose_error[kZ].max_abs, 0.001, 1e-8);
}

TEST(TrackingMetrics, WindowStartsAtFromTime) {
  const Model model = test::rss6();
  const TrackingMetrics m = trackingMetrics(model, syntheticRun(), 0.5);
  EXPECT_DOUBLE_EQ(m.from_s, 0.5);
  EXPECT_NEAR(m.position_error[0].ise, 0.5e-6, 1e-15);
  EXPECT_NEAR(m.saturated_fraction[1], 251.0 / 501.0, 1e-12);
}

TEST(TrackingMetrics, RSquaredOfAPerfectAndAnOppositeFit) {
  const std::vector<double> ref{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> same = ref;
  const std::vector<double> mean{1.5, 1.5, 1.5, 1.5};
  EXPECT_DOUBLE_EQ(rSquared(same, ref), 1.0);
  EXPECT_DOUBLE_EQ(rSquared(mean, ref), 0.0);    // predicting the mean explains nothing
  EXPECT_TRUE(std::isnan(rSquared(ref, mean)));  // flat reference
  EXPECT_TRUE(std::isnan(rSquared(std::vector<double>{1.0}, std::vector<double>{1.0})));
}

}  // namespace
}  // namespace stewart
