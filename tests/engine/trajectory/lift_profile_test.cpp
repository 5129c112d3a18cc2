#include "engine/trajectory/lift_profile.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <vector>

#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::errorOf;

using ::testing::HasSubstr;

constexpr double kRate = 1000.0;
constexpr double kBase = 0.3;  // lowest operating height of the lift [m]

LiftProfile oneMove(double from, double to, double v, double a, double j) {
  LiftProfile p;
  p.name = "move";
  p.start_height = from;
  p.segments = {LiftHold{0.1}, LiftMove{to, v, a, j, 0.0, 0.0}, LiftHold{0.1}};
  return p;
}

// Finite differences of z over the uniformly spaced samples (order 1, 2 or 3), divided by dt^order.
std::vector<double> differences(const PoseTrajectory& t, int order) {
  std::vector<double> d;
  for (int k = 0; k + 1 < t.sampleCount(); ++k)
    if (std::abs(t.times[k + 1] - t.times[k] - 1.0 / kRate) < 1e-9) d.push_back(t.poses[k][kZ]);
  for (int o = 0; o < order; ++o)
    for (std::size_t k = 0; k + 1 < d.size() - o; ++k) d[k] = (d[k + 1] - d[k]) * kRate;
  d.resize(d.size() - order);
  return d;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

void expectReachesTarget(const LiftProfile& p, double target) {
  const PoseTrajectory t = sampleLiftProfile(p, kRate, kBase);
  EXPECT_EQ(t.poses.back()[kZ], kBase + target);
  EXPECT_EQ(t.poses.front()[kZ], kBase + p.start_height);
  const LiftPlan plan(p);
  EXPECT_DOUBLE_EQ(t.times.back(), plan.duration());
  EXPECT_EQ(plan.evaluate(plan.segmentEndTimes()[1]).height, target);  // exact at the move's end
  for (const Pose& pose : t.poses) {
    EXPECT_EQ(pose[kX], 0.0);
    EXPECT_EQ(pose[kY], 0.0);
    EXPECT_EQ(pose[kYaw], 0.0);
  }
}

TEST(LiftProfile, TrapezoidReachesTheSpeedLimitWhenTheDistanceAllows) {
  const LiftProfile p = oneMove(0.010, 0.250, 0.1, 0.5, 0.0);
  expectReachesTarget(p, 0.250);
  const PoseTrajectory t = sampleLiftProfile(p, kRate, kBase);
  EXPECT_NEAR(maxAbs(differences(t, 1)), 0.1, 1e-9);
  EXPECT_LE(maxAbs(differences(t, 2)), 0.5 * (1 + 1e-6));
  EXPECT_NEAR(LiftPlan(p).duration(), 0.1 + 0.2 + 2.2 + 0.2 + 0.1, 1e-12);
}

TEST(LiftProfile, ShortTrapezoidIsATriangleBelowTheSpeedLimit) {
  const LiftProfile p = oneMove(0.0, 0.010, 0.1, 0.5, 0.0);
  expectReachesTarget(p, 0.010);
  const PoseTrajectory t = sampleLiftProfile(p, kRate, kBase);
  const double peak = maxAbs(differences(t, 1));
  EXPECT_LT(peak, 0.1);
  EXPECT_NEAR(peak, std::sqrt(0.010 * 0.5), 1e-3);
  EXPECT_LE(maxAbs(differences(t, 2)), 0.5 * (1 + 1e-6));
}

TEST(LiftProfile, SCurveIsJerkLimitedAndExact) {
  for (const double distance : {0.240, 0.020, 0.005}) {
    SCOPED_TRACE(distance);
    const LiftProfile p = oneMove(0.250, 0.250 - distance, 0.1, 0.5, 5.0);  // downwards
    expectReachesTarget(p, 0.250 - distance);
    const PoseTrajectory t = sampleLiftProfile(p, kRate, kBase);
    const double peak = maxAbs(differences(t, 1));
    if (distance > 0.03)
      EXPECT_NEAR(peak, 0.1, 1e-9);
    else
      EXPECT_LT(peak, 0.1);
    EXPECT_LE(maxAbs(differences(t, 2)), 0.5 * (1 + 1e-6));
    EXPECT_LE(maxAbs(differences(t, 3)), 5.0 * (1 + 1e-5));
    // Velocity and acceleration are continuous: dense steps of the exact plan change them by at most a dt, j dt.
    const LiftPlan plan(p);
    double max_accel = 0.0;
    LiftState previous = plan.evaluate(0.0);
    for (double time = 1e-4; time <= plan.duration(); time += 1e-4) {
      const LiftState s = plan.evaluate(time);
      EXPECT_LE(std::abs(s.velocity - previous.velocity), 0.5 * 1e-4 * (1 + 1e-6));
      EXPECT_LE(std::abs(s.acceleration - previous.acceleration), 5.0 * 1e-4 * (1 + 1e-6));
      EXPECT_LE(std::abs(s.jerk), 5.0);
      max_accel = std::max(max_accel, std::abs(s.acceleration));
      previous = s;
    }
    if (distance >= 0.02)
      EXPECT_NEAR(max_accel, 0.5, 1e-3);  // the acceleration limit is reached
    else
      EXPECT_LT(max_accel, 0.5);
  }
}

TEST(LiftProfile, HoldsHoldAndTiltRampsWithTheMove) {
  LiftProfile p;
  p.name = "tilt";
  p.start_height = 0.0;
  p.segments = {LiftHold{0.5}, LiftMove{0.1, 0.05, 0.5, 0.0, 0.04, -0.02}, LiftHold{1.0},
                LiftMove{0.0, 0.05, 0.5, 0.0, 0.0, 0.0}};
  const LiftPlan plan(p);
  const auto& ends = plan.segmentEndTimes();
  ASSERT_EQ(ends.size(), 4u);
  EXPECT_DOUBLE_EQ(ends[0], 0.5);
  for (double t = 0.0; t <= 0.5; t += 0.05) EXPECT_EQ(plan.evaluate(t).height, 0.0);
  for (double t = ends[1]; t <= ends[2]; t += 0.05) {
    const LiftState s = plan.evaluate(t);
    EXPECT_EQ(s.height, 0.1);
    EXPECT_EQ(s.velocity, 0.0);
    EXPECT_EQ(s.roll, 0.04);
    EXPECT_EQ(s.pitch, -0.02);
  }
  const LiftState half = plan.evaluate(0.5 * (ends[0] + ends[1]));  // symmetric profile: halfway up
  EXPECT_NEAR(half.height, 0.05, 1e-12);
  EXPECT_NEAR(half.roll, 0.02, 1e-12);
  EXPECT_NEAR(half.pitch, -0.01, 1e-12);
  const PoseTrajectory t = sampleLiftProfile(p, 100.0, kBase);
  EXPECT_EQ(t.poses.back()[kZ], kBase);
  EXPECT_EQ(t.poses.back()[kRoll], 0.0);
}

TEST(LiftProfile, ZeroDistanceMoveSetsTheTilt) {
  LiftProfile p;
  p.name = "set";
  p.start_height = 0.1;
  p.segments = {LiftMove{0.1, 0.05, 0.5, 0.0, 0.03, 0.0}, LiftHold{1.0}};
  const LiftPlan plan(p);
  EXPECT_DOUBLE_EQ(plan.duration(), 1.0);
  EXPECT_EQ(plan.evaluate(0.0).roll, 0.03);
}

TEST(LiftProfile, BadLimitsNameProfileAndSegment) {
  LiftProfile p = oneMove(0.0, 0.1, 0.0, 0.5, 0.0);
  EXPECT_THAT(errorOf([&] { LiftPlan plan(p); }), HasSubstr("lift profile \"move\" segment 2: move_to speed"));
  p = oneMove(0.0, 0.1, 0.1, 0.5, -1.0);
  EXPECT_THAT(errorOf([&] { LiftPlan plan(p); }), HasSubstr("move_to jerk"));
  p.segments = {LiftHold{-1.0}};
  EXPECT_THAT(errorOf([&] { LiftPlan plan(p); }), HasSubstr("segment 1: hold duration"));
  EXPECT_THAT(errorOf([&] { sampleLiftProfile(oneMove(0, 0.1, 0.1, 0.5, 0), 0.0); }), HasSubstr("sample rate"));
}

TEST(LiftProfile, Paper002HasSixTestsAtThreeSpeeds) {
  const std::vector<Paper002Test> tests = paper002Tests(0.02, 0.04, 0.06);
  ASSERT_EQ(tests.size(), 18u);
  std::set<std::string> names;
  for (const Paper002Test& t : tests) {
    SCOPED_TRACE(t.profile.name);
    names.insert(t.profile.name);
    const bool tilted = t.test >= 5;
    EXPECT_EQ(t.up, t.test % 2 == 1);
    EXPECT_EQ(t.loaded, t.test >= 3);
    const PoseTrajectory traj = sampleLiftProfile(t.profile, 200.0, kBase);
    EXPECT_EQ(traj.poses.front()[kZ], kBase + (t.up ? 0.010 : 0.250));
    EXPECT_EQ(traj.poses.back()[kZ], kBase + (t.up ? 0.250 : 0.010));
    for (const Pose& pose : traj.poses) {
      EXPECT_EQ(pose[kRoll], tilted ? -0.043633 : 0.0);
      EXPECT_EQ(pose[kPitch], tilted ? 0.043633 : 0.0);
    }
    const double v = (t.speed_index == 1 ? 0.02 : t.speed_index == 2 ? 0.04 : 0.06);
    EXPECT_NEAR(maxAbs([&] {
                  std::vector<double> d;
                  for (int k = 0; k + 2 < traj.sampleCount(); ++k)
                    d.push_back((traj.poses[k + 1][kZ] - traj.poses[k][kZ]) * 200.0);
                  return d;
                }()),
                v, 1e-9);
  }
  EXPECT_EQ(names.size(), 18u);
  EXPECT_TRUE(names.count("test1_unloaded_up_V1"));
  EXPECT_TRUE(names.count("test4_loaded_down_V2"));
  EXPECT_TRUE(names.count("test6_tilted_down_V3"));
  EXPECT_THROW(paper002Tests(0.04, 0.02, 0.06), InputError);
}

}  // namespace
}  // namespace stewart
