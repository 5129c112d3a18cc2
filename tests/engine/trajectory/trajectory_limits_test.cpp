#include "engine/trajectory/trajectory_limits.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/trajectory/pose_trajectory.hpp"
#include "tests/engine/test_models.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using Kind = TrajectoryViolation::Kind;
constexpr double kPi = std::numbers::pi;

// 10 s at 100 Hz of the regular hexapod at rest at 2.0 m (limits: stroke
// [1.6, 2.6] m, 0.6 m/s, 6 m/s^2), into which the tests put excursions.
struct Synthetic {
  std::vector<double> times;
  Eigen::MatrixXd q, qd, qdd;
  Synthetic() {
    const int samples = 1001;
    times.resize(samples);
    for (int k = 0; k < samples; ++k) times[k] = 0.01 * k;
    q = Eigen::MatrixXd::Constant(samples, 6, 2.0);
    qd = Eigen::MatrixXd::Zero(samples, 6);
    qdd = Eigen::MatrixXd::Zero(samples, 6);
  }
  // column(k) = peak * sin(pi (t - t0) / width) for t in [t0, t0 + width].
  static void bump(Eigen::MatrixXd& m, const std::vector<double>& times, int column, double t0, double width,
                   double peak, double offset = 0.0) {
    for (size_t k = 0; k < times.size(); ++k) {
      const double s = (times[k] - t0) / width;
      if (s >= 0 && s <= 1) m(k, column) = offset + peak * std::sin(kPi * s);
    }
  }
};

// First time a bump of `peak` over [t0, t0 + width] exceeds `limit` in magnitude.
double firstCrossing(double t0, double width, double peak, double limit) {
  return t0 + width * std::asin(limit / std::abs(peak)) / kPi;
}

TEST(TrajectoryLimits, WithinLimitsReportsNothing) {
  const Model model = test::regularHexapod();
  Synthetic s;
  Synthetic::bump(s.qd, s.times, 1, 2.0, 1.0, 0.5);
  LimitSummary summary;
  EXPECT_TRUE(checkActuatorLimits(model, s.times, s.q, s.qd, s.qdd, 8, &summary).empty());
  EXPECT_TRUE(summary.withinLimits());
  EXPECT_NEAR(summary.at(1, Kind::Velocity).margin, 0.1, 1e-12);
  EXPECT_NEAR(summary.at(1, Kind::Velocity).time, 2.5, 1e-12);
  EXPECT_NEAR(summary.at(0, Kind::Position).margin, 0.4, 1e-12);
  EXPECT_NEAR(summary.worstMargin(Kind::Acceleration), 6.0, 1e-12);
  EXPECT_FALSE(summary.at(0, Kind::Unreachable).checked);  // only the pose check looks at closure
}

TEST(TrajectoryLimits, VelocityExcursionIsReportedOnceWithTimeValueAndMargin) {
  const Model model = test::regularHexapod();
  Synthetic s;
  Synthetic::bump(s.qd, s.times, 2, 3.0, 0.5, 0.8);  // above 0.6 m/s on leg 2 only
  LimitSummary summary;
  const auto v = checkActuatorLimits(model, s.times, s.q, s.qd, s.qdd, 8, &summary);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, Kind::Velocity);
  EXPECT_EQ(v[0].actuator, 2);
  EXPECT_NEAR(v[0].time, firstCrossing(3.0, 0.5, 0.8, 0.6), 0.01);
  EXPECT_NEAR(v[0].end_time, 3.5 - (firstCrossing(3.0, 0.5, 0.8, 0.6) - 3.0), 0.01);
  EXPECT_NEAR(v[0].value, 0.8, 1e-12);  // the peak sample at 3.25 s
  EXPECT_DOUBLE_EQ(v[0].limit, 0.6);
  EXPECT_NEAR(v[0].margin, -0.2, 1e-12);
  EXPECT_EQ(v[0].unit, "m/s");
  EXPECT_THAT(v[0].describe(), ::testing::HasSubstr("leg 3 velocity 0.8"));  // 1-based in text
  EXPECT_FALSE(summary.withinLimits());
  EXPECT_EQ(summary.at(2, Kind::Velocity).intervals, 1);
  EXPECT_NEAR(summary.at(2, Kind::Velocity).margin, -0.2, 1e-12);
  EXPECT_NEAR(summary.at(3, Kind::Velocity).margin, 0.6, 1e-12);
}

TEST(TrajectoryLimits, NegativeRatesReportTheLowerBound) {
  const Model model = test::regularHexapod();
  Synthetic s;
  Synthetic::bump(s.qdd, s.times, 0, 5.0, 0.2, -7.0);  // below -6 m/s^2 on leg 0
  const auto v = checkActuatorLimits(model, s.times, s.q, s.qd, s.qdd);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, Kind::Acceleration);
  EXPECT_EQ(v[0].actuator, 0);
  EXPECT_NEAR(v[0].time, firstCrossing(5.0, 0.2, 7.0, 6.0), 0.01);
  EXPECT_NEAR(v[0].value, -7.0, 1e-12);
  EXPECT_DOUBLE_EQ(v[0].limit, -6.0);
  EXPECT_NEAR(v[0].margin, -1.0, 1e-12);
  EXPECT_EQ(v[0].unit, "m/s^2");
}

TEST(TrajectoryLimits, StrokeExcursionsAreReportedOncePerInterval) {
  const Model model = test::regularHexapod();
  Synthetic s;
  Synthetic::bump(s.q, s.times, 4, 1.0, 2.0, -0.5, 2.0);  // down to 1.5 m < 1.6 m
  Synthetic::bump(s.q, s.times, 4, 6.0, 2.0, 0.7, 2.0);   // up to 2.7 m > 2.6 m
  const auto v = checkActuatorLimits(model, s.times, s.q, s.qd, s.qdd);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].kind, Kind::Position);
  EXPECT_EQ(v[0].actuator, 4);
  EXPECT_NEAR(v[0].time, firstCrossing(1.0, 2.0, 0.5, 0.4), 0.01);
  EXPECT_NEAR(v[0].value, 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(v[0].limit, 1.6);
  EXPECT_NEAR(v[0].margin, -0.1, 1e-12);
  EXPECT_EQ(v[1].kind, Kind::Position);
  EXPECT_NEAR(v[1].time, firstCrossing(6.0, 2.0, 0.7, 0.6), 0.01);
  EXPECT_NEAR(v[1].value, 2.7, 1e-12);
  EXPECT_DOUBLE_EQ(v[1].limit, 2.6);
  EXPECT_NEAR(v[1].margin, -0.1, 1e-12);
  // With one report per kind and actuator the second interval is counted but not listed.
  LimitSummary summary;
  EXPECT_EQ(checkActuatorLimits(model, s.times, s.q, s.qd, s.qdd, 1, &summary).size(), 1u);
  EXPECT_EQ(summary.at(4, Kind::Position).intervals, 2);
}

TEST(TrajectoryLimits, UnlimitedRatesAndEmptyMatricesAreNotChecked) {
  Model model = test::regularHexapod();
  for (ActuatorLimits& l : model.actuator_limits) l.max_velocity = 0.0;
  Synthetic s;
  Synthetic::bump(s.qd, s.times, 2, 3.0, 0.5, 5.0);
  LimitSummary summary;
  EXPECT_TRUE(checkActuatorLimits(model, s.times, s.q, s.qd, s.qdd, 8, &summary).empty());
  EXPECT_FALSE(summary.at(2, Kind::Velocity).checked);
  EXPECT_TRUE(checkActuatorLimits(model, s.times, s.q, Eigen::MatrixXd(), Eigen::MatrixXd()).empty());
  EXPECT_THROW(checkActuatorLimits(model, s.times, s.q.leftCols(3), s.qd, s.qdd), InputError);
}

// The 6-RSS platform lifted beyond the rods' reach in the middle of the motion.
TEST(TrajectoryLimits, PoseTrajectoryThroughAnUnreachableRegion) {
  const Model model = test::rss6();
  std::vector<double> times;
  std::vector<Pose> poses;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k;
    times.push_back(t);
    const double s = std::sin(kPi * t / 2.0);
    poses.push_back(model.home + makePose(0, 0, 0.06 * s * s, 0, 0, 0));
  }
  // Independent reference: the first sample at which leg 0 cannot close.
  int first = -1, count = 0;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (std::isnan(test::rotaryAngles(model, poses[k])[0])) {
      if (first < 0) first = static_cast<int>(k);
      ++count;
    }
  }
  ASSERT_GT(first, 0) << "test trajectory should leave the reachable region";
  LimitSummary summary;
  const auto v = checkPoseTrajectoryLimits(model, times, poses, 8, &summary);
  int unreachable_reports = 0;
  for (const TrajectoryViolation& x : v) {
    if (x.kind != Kind::Unreachable) continue;
    ++unreachable_reports;
    if (x.actuator != 0) continue;
    EXPECT_DOUBLE_EQ(x.time, times[first]);
    EXPECT_EQ(x.samples, count);
    EXPECT_EQ(x.margin, -count);
    EXPECT_THAT(x.describe(), ::testing::HasSubstr("cannot close"));
  }
  EXPECT_EQ(unreachable_reports, 6);  // every leg, one interval each (the motion is symmetric)
  EXPECT_EQ(summary.at(0, Kind::Unreachable).violating_samples, count);
}

TEST(TrajectoryLimits, PoseTrajectoryReportsStrokeAndConeViolations) {
  Model model = test::regularHexapod();
  std::vector<double> times;
  std::vector<Pose> poses;
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    times.push_back(t);
    poses.push_back(model.home + makePose(0.0, 0.0, 0.8 * std::sin(kPi * t / 3.0), 0, 0, 0));
  }
  // References, recomputed from the model: first sample whose leg 0 is longer
  // than the 2.6 m stroke limit, and leg 0's upper cone angle (rotation-free
  // motion: the angle between the leg and its home direction).
  const Leg& leg = model.legs[0];
  std::vector<double> cone;
  int first_stroke = -1;
  for (size_t k = 0; k < poses.size(); ++k) {
    const Vec3 s = poses[k].head<3>() + leg.platform - leg.base;
    cone.push_back(std::acos(std::clamp(s.normalized().dot(leg.upper_joint_axis), -1.0, 1.0)));
    if (first_stroke < 0 && s.norm() > 2.6) first_stroke = static_cast<int>(k);
  }
  ASSERT_GT(first_stroke, 0);
  const double cone_limit = 0.5 * *std::max_element(cone.begin(), cone.end());
  model.joint_limits.upper_cone_max = cone_limit;
  const int first_cone =
      static_cast<int>(std::find_if(cone.begin(), cone.end(), [&](double a) { return a > cone_limit; }) - cone.begin());

  const auto v = checkPoseTrajectoryLimits(model, times, poses);
  bool stroke = false, upper_cone = false;
  for (const TrajectoryViolation& x : v) {
    EXPECT_NE(x.kind, Kind::Unreachable);  // prismatic legs always close
    if (x.actuator != 0) continue;
    if (x.kind == Kind::Position) {
      stroke = true;
      EXPECT_DOUBLE_EQ(x.time, times[first_stroke]);
      EXPECT_DOUBLE_EQ(x.limit, 2.6);
      EXPECT_NEAR(x.margin, 2.6 - x.value, 1e-15);
    }
    if (x.kind == Kind::UpperCone) {
      upper_cone = true;
      EXPECT_DOUBLE_EQ(x.time, times[first_cone]);
      EXPECT_NEAR(x.value, *std::max_element(cone.begin(), cone.end()), 1e-9);
      EXPECT_NEAR(x.margin, cone_limit - x.value, 1e-15);
    }
  }
  EXPECT_TRUE(stroke);
  EXPECT_TRUE(upper_cone);
}

// --- Motion limits (the Cartesian envelope) ---------------------------------

// A yaw sine of amplitude `amplitude` [rad] and frequency f [Hz] about a pose,
// 1 kHz over one period.
PoseTrajectory yawSine(const Pose& centre, double amplitude, double f, double z_amplitude = 0.0) {
  PoseTrajectory t;
  for (int k = 0; k <= 1000; ++k) {
    const double time = k / (1000.0 * f);
    Pose p = centre;
    p[kYaw] += amplitude * std::sin(2 * kPi * f * time);
    p[kZ] += z_amplitude * std::sin(2 * kPi * f * time);
    t.times.push_back(time);
    t.poses.push_back(p);
  }
  return t;
}

TEST(TrajectoryLimits, MotionLimitsBoundThePlatformsTwistPerCoordinate) {
  // Yaw 10 deg at 0.5 Hz: angular velocity up to 10 deg * pi = 31.4 deg/s and
  // acceleration 10 deg * pi^2 = 98.7 deg/s^2 about the base z axis.
  const double deg = kPi / 180.0;
  const Model model =
      test::exampleWithMotionLimits(
          {{"yaw",
            {{"min_deg", -8.0}, {"max_deg", 30.0}, {"max_velocity_deg", 30.0}, {"max_acceleration_deg", 120.0}}}})
          .model;
  const PoseTrajectory t = yawSine(model.home, 10.0 * deg, 0.5);
  LimitSummary summary;
  const std::vector<TrajectoryViolation> v = checkPoseTrajectoryLimits(model, t.times, t.poses, 8, &summary);
  EXPECT_FALSE(summary.withinLimits());
  std::vector<TrajectoryViolation> velocity, range;
  for (const TrajectoryViolation& x : v) {
    if (x.kind == Kind::PoseVelocity) velocity.push_back(x);
    if (x.kind == Kind::PoseRange) range.push_back(x);
    EXPECT_TRUE(x.kind == Kind::PoseVelocity || x.kind == Kind::PoseRange) << x.describe();
  }
  // Fast at both ends and mid-period, each one interval (the ends of the period are apart).
  ASSERT_EQ(velocity.size(), 3u);
  EXPECT_EQ(velocity[0].actuator, kYaw);
  EXPECT_EQ(velocity[0].unit, "rad/s");
  EXPECT_NEAR(std::abs(velocity[1].value), 10.0 * deg * kPi, 1e-5);
  EXPECT_NEAR(velocity[1].margin, 30.0 * deg - 10.0 * deg * kPi, 1e-5);
  EXPECT_THAT(velocity[1].describe(), ::testing::HasSubstr("yaw pose_velocity"));
  // Yaw below -8 deg from t where sin = -0.8: one interval around t = 1.5 s.
  ASSERT_EQ(range.size(), 1u);
  EXPECT_NEAR(range[0].value, -10.0 * deg, 1e-9);
  EXPECT_NEAR(range[0].limit, -8.0 * deg, 1e-12);
  EXPECT_NEAR(range[0].time, 1.0 + std::asin(0.8) / kPi, 2e-3);
  // The acceleration (98.7 deg/s^2) stays inside its 120 deg/s^2.
  EXPECT_NEAR(summary.at(kYaw, Kind::PoseAcceleration).margin, (120.0 - 10.0 * kPi * kPi) * deg, 1e-4);
  EXPECT_EQ(summary.at(kYaw, Kind::PoseAcceleration).violating_samples, 0);
  EXPECT_FALSE(summary.at(kX, Kind::PoseVelocity).checked);
  // The actuators' own checks are unchanged by the motion limits.
  const Model plain = test::exampleWithMotionLimits(nullptr).model;
  LimitSummary plain_summary;
  checkPoseTrajectoryLimits(plain, t.times, t.poses, 8, &plain_summary);
  EXPECT_TRUE(plain_summary.withinLimits());
  EXPECT_DOUBLE_EQ(plain_summary.worstMargin(Kind::Velocity), summary.worstMargin(Kind::Velocity));
}

TEST(TrajectoryLimits, TheTwistOfATiltedPlatformIsTheAngularVelocityNotTheEulerRates) {
  // Roll swinging at a fixed 20 deg of pitch turns about the pitched x axis
  // (cos 20, 0, -sin 20): the base-frame angular velocity has a yaw component
  // sin 20 times the roll rate, and the roll component is cos 20 times it.
  const double deg = kPi / 180.0;
  const Model model =
      test::exampleWithMotionLimits({{"roll", {{"max_velocity_deg", 100.0}}}, {"yaw", {{"max_velocity_deg", 100.0}}}})
          .model;
  Pose centre = model.home;
  centre[kPitch] = 20.0 * deg;
  PoseTrajectory t = yawSine(centre, 0.0, 0.5);
  for (std::size_t k = 0; k < t.times.size(); ++k) t.poses[k][kRoll] = 1.0 * deg * std::sin(kPi * t.times[k]);
  LimitSummary summary;
  checkMotionLimits(model, t.times, t.poses, 8, &summary);
  const double roll_rate = 1.0 * deg * kPi;  // peak
  EXPECT_NEAR(100.0 * deg - summary.at(kRoll, Kind::PoseVelocity).margin, std::cos(20.0 * deg) * roll_rate, 1e-6);
  EXPECT_NEAR(100.0 * deg - summary.at(kYaw, Kind::PoseVelocity).margin, std::sin(20.0 * deg) * roll_rate, 1e-6);
}

TEST(TrajectoryLimits, TheConditionBoundIsCheckedAtEverySample) {
  // Heave of +-0.35 m: raised, the legs steepen and the condition number rises past 1.9.
  const Model model = test::exampleWithMotionLimits({{"max_condition_number", 1.9}}).model;
  const PoseTrajectory t = yawSine(model.home, 0.0, 0.5, -0.35);
  LimitSummary summary;
  const std::vector<TrajectoryViolation> v = checkMotionLimits(model, t.times, t.poses, 8, &summary);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, Kind::ConditionNumber);
  EXPECT_GT(v[0].time, 1.0);  // in the raised half (1 s to 2 s)
  EXPECT_LT(v[0].end_time, 2.0);
  Pose highest = model.home;
  highest[kZ] += 0.35;
  EXPECT_NEAR(v[0].value, analyzeJacobian(model, highest).condition_number, 1e-9);
  EXPECT_GT(v[0].value, 1.9);
  EXPECT_THAT(v[0].describe(), ::testing::HasSubstr("condition number"));
  EXPECT_EQ(summary.intervals(), 1);
  EXPECT_TRUE(checkMotionLimits(test::exampleWithMotionLimits(nullptr).model, t.times, t.poses).empty());
}

}  // namespace
}  // namespace stewart
