#include "engine/trajectory/cubic_planner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "engine/core/error.hpp"

namespace stewart {
namespace {

// Non-uniform knot times and smooth-but-irregular values for n actuators.
struct Knots {
  std::vector<double> times;
  Eigen::MatrixXd values;
};

Knots randomKnots(int count, int actuators, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(0.1, 0.6), value(-0.5, 0.5);
  Knots k;
  k.times.resize(count);
  k.values.resize(count, actuators);
  double t = 1.5;
  for (int j = 0; j < count; ++j) {
    k.times[j] = t;
    t += step(rng);
    for (int i = 0; i < actuators; ++i) k.values(j, i) = value(rng);
  }
  return k;
}

// Position, velocity and acceleration of one segment's polynomial at local time dt.
Eigen::Vector3d polynomial(const Eigen::MatrixXd& c, int segment, double dt) {
  const auto a = c.row(segment);
  return {a[0] + dt * (a[1] + dt * (a[2] + dt * a[3])), a[1] + dt * (2 * a[2] + 3 * dt * a[3]),
          2 * a[2] + 6 * dt * a[3]};
}

TEST(CubicPlanner, InterpolatesEveryKnotAndStartsAndEndsAtRest) {
  const Knots k = randomKnots(25, 3, 7);
  const CubicJointPlan plan = CubicJointPlan::fit(k.times, k.values);
  ASSERT_EQ(plan.actuatorCount(), 3);
  ASSERT_EQ(plan.segmentCount(), 24);
  VecN q, qd, qdd;
  for (size_t j = 0; j < k.times.size(); ++j) {
    plan.evaluate(k.times[j], q, qd, qdd);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(q[i], k.values(j, i), 1e-12) << "knot " << j << " actuator " << i;
  }
  plan.evaluate(plan.startTime(), q, qd, qdd);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-12);
  plan.evaluate(plan.endTime(), q, qd, qdd);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CubicPlanner, VelocityAndAccelerationAreContinuousAtInteriorKnots) {
  const Knots k = randomKnots(40, 6, 11);
  const CubicJointPlan plan = CubicJointPlan::fit(k.times, k.values);
  for (int i = 0; i < 6; ++i) {
    const Eigen::MatrixXd c = plan.coefficients(i);
    for (int j = 1; j < plan.segmentCount(); ++j) {
      const Eigen::Vector3d left = polynomial(c, j - 1, k.times[j] - k.times[j - 1]);
      const Eigen::Vector3d right = polynomial(c, j, 0.0);
      EXPECT_NEAR(left[0], right[0], 1e-12) << "position, knot " << j;
      EXPECT_NEAR(left[1], right[1], 1e-10) << "velocity, knot " << j;
      EXPECT_NEAR(left[2], right[2], 1e-8) << "acceleration, knot " << j;
    }
  }
}

TEST(CubicPlanner, ReproducesACubicWithZeroEndSlopes) {
  // p(t) = B + A (3 s^2 - 2 s^3), s = (t - t0) / T: p'(t0) = p'(t0 + T) = 0, so
  // the clamped spline through samples of p is p itself.
  const double t0 = 0.5, T = 3.0, A = 0.7, B = -0.2;
  auto p = [&](double t) {
    const double s = (t - t0) / T;
    return Eigen::Vector3d(B + A * (3 * s * s - 2 * s * s * s), A * (6 * s - 6 * s * s) / T,
                           A * (6 - 12 * s) / (T * T));
  };
  const std::vector<double> times{0.5, 0.7, 1.4, 1.5, 2.2, 3.0, 3.5};
  Eigen::MatrixXd values(times.size(), 1);
  for (size_t j = 0; j < times.size(); ++j) values(j, 0) = p(times[j])[0];
  const CubicJointPlan plan = CubicJointPlan::fit(times, values);
  VecN q, qd, qdd;
  for (double t = t0; t <= t0 + T; t += 0.0137) {
    plan.evaluate(t, q, qd, qdd);
    const Eigen::Vector3d e = p(t);
    EXPECT_NEAR(q[0], e[0], 1e-12) << t;
    EXPECT_NEAR(qd[0], e[1], 1e-12) << t;
    EXPECT_NEAR(qdd[0], e[2], 1e-11) << t;
  }
}

TEST(CubicPlanner, TwoKnotsGiveTheRestToRestCubic) {
  const std::vector<double> times{0.0, 2.0};
  Eigen::MatrixXd values(2, 1);
  values << 1.0, 3.0;
  const CubicJointPlan plan = CubicJointPlan::fit(times, values);
  const Eigen::MatrixXd c = plan.coefficients(0);
  EXPECT_NEAR(c(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(c(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(c(0, 2), 3.0 * 2.0 / 4.0, 1e-14);   // 3 (q1 - q0) / T^2
  EXPECT_NEAR(c(0, 3), -2.0 * 2.0 / 8.0, 1e-14);  // -2 (q1 - q0) / T^3
}

TEST(CubicPlanner, HoldsTheEndValuesAtRestOutsideTheKnots) {
  const Knots k = randomKnots(6, 2, 3);
  const CubicJointPlan plan = CubicJointPlan::fit(k.times, k.values);
  VecN q, qd, qdd;
  plan.evaluate(plan.startTime() - 1.0, q, qd, qdd);
  EXPECT_EQ(q[0], k.values(0, 0));
  EXPECT_EQ(q[1], k.values(0, 1));
  EXPECT_EQ(qd.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(qdd.cwiseAbs().maxCoeff(), 0.0);
  plan.evaluate(plan.endTime() + 1.0, q, qd, qdd);
  EXPECT_NEAR(q[0], k.values(5, 0), 1e-12);
  EXPECT_NEAR(q[1], k.values(5, 1), 1e-12);
  EXPECT_EQ(qd.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(qdd.cwiseAbs().maxCoeff(), 0.0);
}

TEST(CubicPlanner, SequentialSamplerMatchesTheSearchingEvaluator) {
  const Knots k = randomKnots(30, 4, 5);
  const CubicJointPlan plan = CubicJointPlan::fit(k.times, k.values);
  CubicJointPlan::Sampler sampler(plan);
  VecN q1, qd1, qdd1, q2, qd2, qdd2;
  std::vector<double> times;
  for (double t = plan.startTime() - 0.3; t < plan.endTime() + 0.3; t += 0.01) times.push_back(t);
  times.push_back(plan.startTime() + 0.5);      // backwards in time
  for (double t : k.times) times.push_back(t);  // exactly on the knots
  for (double t : times) {
    plan.evaluate(t, q1, qd1, qdd1);
    sampler.evaluate(t, q2, qd2, qdd2);
    EXPECT_EQ(q1, q2) << t;
    EXPECT_EQ(qd1, qd2) << t;
    EXPECT_EQ(qdd1, qdd2) << t;
  }
  Eigen::MatrixXd Q, Qd, Qdd;
  plan.sample(times, Q, Qd, Qdd);
  ASSERT_EQ(Q.rows(), static_cast<Eigen::Index>(times.size()));
  plan.evaluate(times[17], q1, qd1, qdd1);
  EXPECT_EQ(Q.row(17).transpose(), q1);
  EXPECT_EQ(Qdd.row(17).transpose(), qdd1);
}

// Paper 001: 480 points at 0.25 s of breathing motion per joint, 6 joints.
TEST(CubicPlanner, PaperSetup480PointsSixJoints) {
  std::vector<double> times(480);
  Eigen::MatrixXd angles(480, 6);
  for (int j = 0; j < 480; ++j) {
    times[j] = 0.25 * j;
    for (int i = 0; i < 6; ++i) {
      // Breathing at ~0.25 Hz around the home crank angle, a different phase per joint.
      angles(j, i) =
          0.5236 + 0.05 * std::sin(2 * std::numbers::pi * 0.25 * times[j] + i) + 0.01 * std::cos(0.9 * times[j]);
    }
  }
  const CubicJointPlan plan = CubicJointPlan::fit(times, angles);
  EXPECT_EQ(plan.actuatorCount(), 6);
  EXPECT_EQ(plan.segmentCount(), 479);
  EXPECT_DOUBLE_EQ(plan.endTime(), 119.75);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(plan.coefficients(i).rows(), 479);
  VecN q, qd, qdd;
  for (int j = 0; j < 480; ++j) {
    plan.evaluate(times[j], q, qd, qdd);
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(q[i], angles(j, i), 1e-12);
  }
  plan.evaluate(0.0, q, qd, qdd);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-12);
  plan.evaluate(119.75, q, qd, qdd);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-12);
  // Away from the ends the planned velocity follows the data's (about 0.08 rad/s peak).
  plan.evaluate(60.1, q, qd, qdd);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 0.1);
}

TEST(CubicPlanner, RejectsTimesThatDoNotIncreaseNamingTheIndex) {
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(5, 2);
  const std::vector<double> times{0.0, 1.0, 2.0, 2.0, 3.0};
  try {
    CubicJointPlan::fit(times, values);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("[3]"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("strictly increasing"));
  }
  EXPECT_THROW(CubicJointPlan::fit(std::vector<double>{0.0, 1.0}, values), InputError);  // row count
  EXPECT_THROW(CubicJointPlan::fit(std::vector<double>{0.0}, Eigen::MatrixXd::Zero(1, 2)), InputError);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(2, 1);
  bad(1, 0) = std::nan("");
  EXPECT_THROW(CubicJointPlan::fit(std::vector<double>{0.0, 1.0}, bad), InputError);
}

}  // namespace
}  // namespace stewart
