#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/kinematics/kinematics.hpp"
#include "tests/engine/test_models.hpp"

namespace stewart {
namespace {

using test::deg;

// The pose reached by moving along a unit twist for time h: the origin moves by
// v h, the orientation turns by exp(w h) in the base frame.
Pose applyTwist(const Pose& pose, const Twist& twist, double h) {
  Pose p = pose;
  p.head<3>() += h * twist.head<3>();
  const Vec3 w = twist.tail<3>();
  Mat3 turn = Mat3::Identity();
  if (w.norm() > 0) turn = Eigen::AngleAxisd(w.norm() * h, w.normalized()).toRotationMatrix();
  p.tail<3>() = rpyFromRotation(turn * rotationOf(pose));
  return p;
}

VecN coordinates(const Model& m, const Pose& p) {
  VecN q;
  EXPECT_TRUE(actuatorCoordinates(m, p, q)) << p.transpose();
  return q;
}

VecN centralDifference(const Model& m, const Pose& plus, const Pose& minus, double h) {
  VecN d = coordinates(m, plus) - coordinates(m, minus);
  if (m.isRotary())
    for (int i = 0; i < d.size(); ++i) d[i] = wrapAngle(d[i]);
  return d / (2 * h);
}

std::vector<Pose> testPoses(const Model& m, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Pose> out{m.home};
  while (static_cast<int>(out.size()) < count) {
    const Pose p = test::randomPoseNearHome(m, rng);
    if (inverseKinematics(m, p).withinLimits()) out.push_back(p);
  }
  return out;
}

class JacobianFamily : public ::testing::TestWithParam<int> {
 protected:
  Model model() const { return test::allFamilies()[GetParam()]; }
};

TEST_P(JacobianFamily, ActuatorJacobianMatchesFiniteDifferences) {
  const Model m = model();
  const double h = 1e-6;
  for (const Pose& pose : testPoses(m, 25, 41 + GetParam())) {
    const VecN q = coordinates(m, pose);
    const MatN6 J = actuatorJacobian(m, pose, q);
    ASSERT_EQ(J.rows(), m.legCount());
    ASSERT_TRUE(J.allFinite());
    const double scale = std::max(1.0, J.cwiseAbs().maxCoeff());
    for (int k = 0; k < 6; ++k) {
      const Twist e = Twist::Unit(k);
      const VecN fd = centralDifference(m, applyTwist(pose, e, h), applyTwist(pose, e, -h), h);
      EXPECT_LT((J.col(k) - fd).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << m.name << " twist direction " << k << "\nJ col: " << J.col(k).transpose() << "\nfd:    " << fd.transpose()
          << "\npose " << pose.transpose();
    }
  }
}

TEST_P(JacobianFamily, DofJacobianMatchesFiniteDifferencesInFreeCoordinates) {
  const Model m = model();
  const double h = 1e-6;
  const std::vector<int> free = m.freeCoordinateIndices();
  for (const Pose& pose : testPoses(m, 25, 51 + GetParam())) {
    const JacobianReport rep = analyzeJacobian(m, pose);
    ASSERT_EQ(rep.dof_jacobian.rows(), m.legCount());
    ASSERT_EQ(rep.dof_jacobian.cols(), m.dof());
    const VecN q = coordinates(m, pose);
    EXPECT_LT((rep.jacobian - actuatorJacobian(m, pose, q)).cwiseAbs().maxCoeff(), 1e-12);
    const double scale = std::max(1.0, rep.dof_jacobian.cwiseAbs().maxCoeff());
    for (int c = 0; c < m.dof(); ++c) {
      Pose plus = pose, minus = pose;
      plus[free[c]] += h;
      minus[free[c]] -= h;
      const VecN fd = centralDifference(m, plus, minus, h);
      EXPECT_LT((rep.dof_jacobian.col(c) - fd).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << m.name << " coordinate " << free[c] << "\nJ col: " << rep.dof_jacobian.col(c).transpose()
          << "\nfd:    " << fd.transpose();
    }
  }
}

TEST_P(JacobianFamily, ConditionAndProximityMeasures) {
  const Model m = model();
  for (const Pose& pose : testPoses(m, 20, 61 + GetParam())) {
    const JacobianReport rep = analyzeJacobian(m, pose);
    EXPECT_TRUE(std::isfinite(rep.condition_number)) << m.name;
    EXPECT_GE(rep.condition_number, 1.0) << m.name;
    EXPECT_LT(rep.condition_number, 1e4) << m.name << " (well inside the workspace)";
    EXPECT_GT(rep.parallel_proximity, 0.0) << m.name;
    EXPECT_LE(rep.parallel_proximity, 1.0 + 1e-12) << m.name;
    EXPECT_GT(rep.serial_proximity, 0.0) << m.name;
    EXPECT_LE(rep.serial_proximity, 1.0 + 1e-12) << m.name;
    if (!m.isRotary()) {
      EXPECT_DOUBLE_EQ(rep.serial_proximity, 1.0) << m.name;
    } else {
      // Smallest |cos| between the rod and the crank-tip velocity.
      const VecN q = coordinates(m, pose);
      const Mat3 R = rotationOf(pose);
      double smallest = 1.0;
      for (int i = 0; i < m.legCount(); ++i) {
        const Leg& leg = m.legs[i];
        const Vec3 rod = (pose.head<3>() + R * leg.platform - crankTip(leg, q[i])).normalized();
        const Vec3 tip_velocity = -std::sin(q[i]) * leg.crank_u + std::cos(q[i]) * leg.crank_v;
        smallest = std::min(smallest, std::abs(rod.dot(tip_velocity)));
      }
      EXPECT_NEAR(rep.serial_proximity, smallest, 1e-9) << m.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, JacobianFamily, ::testing::Values(0, 1, 2, 3),
                         [](const auto& info) { return test::familyTestName(info.param); });

TEST(Jacobian, ConditionNumberAtHome) {
  for (const Model& m : test::allFamilies()) {
    const JacobianReport rep = analyzeJacobian(m, m.home);
    EXPECT_TRUE(std::isfinite(rep.condition_number)) << m.name;
    EXPECT_GE(rep.condition_number, 1.0) << m.name;
  }
  // Symmetric poses of the regular hexapod (turned by 120 deg) are equally conditioned.
  const Model m = test::regularHexapod();
  const Pose p1 = makePose(0.1, 0.0, 2.1, 0, 0, 0);
  const Vec3 t2 = Eigen::AngleAxisd(2 * std::numbers::pi / 3, Vec3::UnitZ()) * Vec3(0.1, 0.0, 2.1);
  const Pose p2 = makePose(t2.x(), t2.y(), t2.z(), 0, 0, 0);
  EXPECT_NEAR(analyzeJacobian(m, p1).condition_number, analyzeJacobian(m, p2).condition_number, 1e-9);
  EXPECT_NEAR(analyzeJacobian(m, p1).parallel_proximity, analyzeJacobian(m, p2).parallel_proximity, 1e-9);
}

TEST(Jacobian, ParallelProximityDropsNearAParallelSingularity) {
  // Fichter's singularity: the semi-regular hexapod turned by 90 deg about z
  // is singular at any height.
  const Model m = test::regularHexapod();
  double lowest = 1.0;
  for (double yaw = 0; yaw < deg(120); yaw += deg(0.5)) {
    const JacobianReport rep = analyzeJacobian(m, makePose(0, 0, 2.0, 0, 0, yaw));
    lowest = std::min(lowest, rep.parallel_proximity);
  }
  const double at_home = analyzeJacobian(m, m.home).parallel_proximity;
  EXPECT_LT(lowest, 0.2 * at_home);
  EXPECT_LT(analyzeJacobian(m, makePose(0, 0, 2.0, 0, 0, deg(90))).parallel_proximity, 1e-6);
  EXPECT_LT(analyzeJacobian(m, makePose(0.1, -0.1, 1.7, 0, 0, deg(-90))).parallel_proximity, 1e-6);
  EXPECT_GT(analyzeJacobian(m, makePose(0, 0, 2.0, 0, 0, deg(80))).parallel_proximity, 1e-3);
}

TEST(Jacobian, SerialProximityOfRss6VanishesWhereCrankAndRodAlign) {
  const Model m = test::rss6();
  // Heave up until the legs can no longer close: there crank and rod are collinear.
  double lo = m.home[kZ], hi = m.home[kZ] + 0.2;
  ASSERT_TRUE(inverseKinematics(m, m.home).reachable);
  ASSERT_FALSE(inverseKinematics(m, makePose(0, 0, hi, 0, 0, 0)).reachable);
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    VecN q;
    (actuatorCoordinates(m, makePose(0, 0, mid, 0, 0, 0), q) ? lo : hi) = mid;
  }
  const double home_value = analyzeJacobian(m, m.home).serial_proximity;
  EXPECT_GT(home_value, 0.2);
  double previous = home_value;
  for (double gap : {1e-2, 1e-3, 1e-5, 1e-7, 1e-9}) {
    const JacobianReport rep = analyzeJacobian(m, makePose(0, 0, lo - gap, 0, 0, 0));
    EXPECT_LT(rep.serial_proximity, previous) << "gap " << gap;
    previous = rep.serial_proximity;
  }
  EXPECT_LT(previous, 1e-3);
  // The prismatic hexapod has no serial singularity.
  EXPECT_DOUBLE_EQ(analyzeJacobian(test::regularHexapod(), makePose(0.3, 0, 2.4, 0.1, 0, 0)).serial_proximity, 1.0);
}

}  // namespace
}  // namespace stewart
