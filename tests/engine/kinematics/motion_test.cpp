#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "engine/kinematics/kinematics.hpp"
#include "tests/engine/test_models.hpp"

namespace stewart {
namespace {

// A smooth analytic trajectory in every free coordinate: home + a_i sin(w_i t + phi_i).
struct SineTrajectory {
  Pose home;
  Vec6 amplitude, omega, phase;

  explicit SineTrajectory(const Model& m) {
    home = m.home;
    amplitude = 0.6 * test::motionAmplitude(m);
    for (int i = 0; i < 6; ++i) {
      if (!m.free_coordinates[i]) amplitude[i] = 0.0;
      omega[i] = 1.1 + 0.37 * i;
      phase[i] = 0.4 + 0.9 * i;
    }
  }
  Pose pose(double t) const {
    Pose p = home;
    for (int i = 0; i < 6; ++i) p[i] += amplitude[i] * std::sin(omega[i] * t + phase[i]);
    return p;
  }
  Vec6 rates(double t) const {
    Vec6 r;
    for (int i = 0; i < 6; ++i) r[i] = amplitude[i] * omega[i] * std::cos(omega[i] * t + phase[i]);
    return r;
  }
  Vec6 accelerations(double t) const {
    Vec6 a;
    for (int i = 0; i < 6; ++i) a[i] = -amplitude[i] * omega[i] * omega[i] * std::sin(omega[i] * t + phase[i]);
    return a;
  }
};

VecN ik(const Model& m, const Pose& p) {
  VecN q;
  EXPECT_TRUE(actuatorCoordinates(m, p, q));
  return q;
}

struct Exact {
  VecN q, qd, qdd;
};
Exact exactMotion(const Model& m, const SineTrajectory& traj, double t) {
  Exact e;
  const Pose p = traj.pose(t);
  const bool ok = actuatorMotion(m, p, twistFromPoseRates(p, traj.rates(t)),
                                 twistDotFromPoseRates(p, traj.rates(t), traj.accelerations(t)), e.q, e.qd, e.qdd);
  EXPECT_TRUE(ok) << m.name << " t=" << t;
  return e;
}

class MotionFamily : public ::testing::TestWithParam<int> {
 protected:
  Model model() const { return test::allFamilies()[GetParam()]; }
};

TEST_P(MotionFamily, ActuatorMotionMatchesFiniteDifferencesOfIk) {
  const Model m = model();
  const SineTrajectory traj(m);
  const double h = 1e-3;
  for (double t = 0.0; t < 6.0; t += 0.37) {
    ASSERT_TRUE(inverseKinematics(m, traj.pose(t)).reachable) << "t=" << t;
    const Exact e = exactMotion(m, traj, t);
    ASSERT_EQ(e.q.size(), m.legCount());
    const VecN q0 = ik(m, traj.pose(t));
    const VecN qp1 = ik(m, traj.pose(t + h)), qm1 = ik(m, traj.pose(t - h));
    const VecN qp2 = ik(m, traj.pose(t + 2 * h)), qm2 = ik(m, traj.pose(t - 2 * h));
    // Fourth-order central differences.
    const VecN qd_fd = (-qp2 + 8 * qp1 - 8 * qm1 + qm2) / (12 * h);
    const VecN qdd_fd = (-qp2 + 16 * qp1 - 30 * q0 + 16 * qm1 - qm2) / (12 * h * h);
    EXPECT_LT((e.q - q0).cwiseAbs().maxCoeff(), 1e-12) << m.name << " t=" << t;
    const double vs = std::max(1e-3, qd_fd.cwiseAbs().maxCoeff());
    const double as = std::max(1e-3, qdd_fd.cwiseAbs().maxCoeff());
    EXPECT_LT((e.qd - qd_fd).cwiseAbs().maxCoeff(), 1e-7 * vs)
        << m.name << " t=" << t << "\nqd " << e.qd.transpose() << "\nfd " << qd_fd.transpose();
    EXPECT_LT((e.qdd - qdd_fd).cwiseAbs().maxCoeff(), 1e-5 * as)
        << m.name << " t=" << t << "\nqdd " << e.qdd.transpose() << "\nfd  " << qdd_fd.transpose();
    // The motion is not trivial.
    EXPECT_GT(qd_fd.cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST_P(MotionFamily, ActuatorMotionAtRestIsZero) {
  const Model m = model();
  VecN q, qd, qdd;
  ASSERT_TRUE(actuatorMotion(m, m.home, Twist::Zero(), Twist::Zero(), q, qd, qdd));
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(qdd.cwiseAbs().maxCoeff(), 1e-15);
}

struct TrajectoryErrors {
  double position = 0, velocity = 0, acceleration = 0;
};

// Errors of actuatorTrajectory against the exact motion on the grid times(N);
// the acceleration error is taken over the interior samples.
TrajectoryErrors trajectoryErrors(const Model& m, const SineTrajectory& traj, const std::vector<double>& times) {
  std::vector<Pose> poses;
  for (double t : times) poses.push_back(traj.pose(t));
  const ActuatorTrajectory at = actuatorTrajectory(m, times, poses);
  const int n = m.legCount(), N = static_cast<int>(times.size());
  EXPECT_EQ(at.time.size(), times.size());
  EXPECT_EQ(at.position.rows(), N);
  EXPECT_EQ(at.position.cols(), n);
  EXPECT_EQ(at.velocity.rows(), N);
  EXPECT_EQ(at.acceleration.rows(), N);
  EXPECT_TRUE(at.unreachable_samples.empty());
  TrajectoryErrors err;
  for (int k = 0; k < N; ++k) {
    const Exact e = exactMotion(m, traj, times[k]);
    for (int i = 0; i < n; ++i) {
      err.position = std::max(err.position, std::abs(at.position(k, i) - e.q[i]));
      err.velocity = std::max(err.velocity, std::abs(at.velocity(k, i) - e.qd[i]));
      if (k > 0 && k + 1 < N) err.acceleration = std::max(err.acceleration, std::abs(at.acceleration(k, i) - e.qdd[i]));
    }
  }
  return err;
}

std::vector<double> grid(int N, double T, const std::function<double(double)>& warp) {
  std::vector<double> t(N);
  for (int k = 0; k < N; ++k) t[k] = T * warp(static_cast<double>(k) / (N - 1));
  return t;
}

TEST_P(MotionFamily, TrajectoryConvergesAtSecondOrderOnUniformGrid) {
  const Model m = model();
  const SineTrajectory traj(m);
  auto uniform = [](double s) { return s; };
  const TrajectoryErrors coarse = trajectoryErrors(m, traj, grid(61, 3.0, uniform));
  const TrajectoryErrors fine = trajectoryErrors(m, traj, grid(121, 3.0, uniform));
  EXPECT_LT(coarse.position, 1e-12);
  EXPECT_LT(fine.position, 1e-12);
  const double rv = coarse.velocity / fine.velocity, ra = coarse.acceleration / fine.acceleration;
  EXPECT_GT(rv, 3.0) << m.name << " velocity errors " << coarse.velocity << " -> " << fine.velocity;
  EXPECT_LT(rv, 5.5) << m.name;
  EXPECT_GT(ra, 3.0) << m.name << " acceleration errors " << coarse.acceleration << " -> " << fine.acceleration;
  EXPECT_LT(ra, 5.5) << m.name;
  // And the values approach the exact ones.
  const Exact e = exactMotion(m, traj, 1.5);
  EXPECT_LT(fine.velocity, 0.01 * std::max(1e-3, e.qd.cwiseAbs().maxCoeff()) + 1e-6);
}

TEST_P(MotionFamily, TrajectoryOnSmoothNonUniformGrid) {
  const Model m = model();
  const SineTrajectory traj(m);
  // Monotone warp: local steps vary by a factor of about 1.9 across the grid.
  auto warp = [](double s) { return s + 0.3 * std::sin(2 * std::numbers::pi * s) / (2 * std::numbers::pi); };
  const TrajectoryErrors coarse = trajectoryErrors(m, traj, grid(61, 3.0, warp));
  const TrajectoryErrors fine = trajectoryErrors(m, traj, grid(121, 3.0, warp));
  const double rv = coarse.velocity / fine.velocity, ra = coarse.acceleration / fine.acceleration;
  EXPECT_GT(rv, 3.0) << m.name << " velocity errors " << coarse.velocity << " -> " << fine.velocity;
  EXPECT_LT(rv, 5.5) << m.name;
  EXPECT_GT(ra, 3.0) << m.name << " acceleration errors " << coarse.acceleration << " -> " << fine.acceleration;
  EXPECT_LT(ra, 5.5) << m.name;
}

TEST_P(MotionFamily, TrajectoryOnAlternatingGrid) {
  // Steps alternate 0.7 h, 1.3 h: the three-point first derivative stays second
  // order; the second derivative is at least first order.
  const Model m = model();
  const SineTrajectory traj(m);
  auto alternating = [](int N, double T) {
    std::vector<double> t{0.0};
    const double h = T / (N - 1);
    for (int k = 1; k < N; ++k) t.push_back(t.back() + h * (k % 2 ? 0.7 : 1.3));
    return t;
  };
  const TrajectoryErrors coarse = trajectoryErrors(m, traj, alternating(61, 3.0));
  const TrajectoryErrors fine = trajectoryErrors(m, traj, alternating(121, 3.0));
  EXPECT_LT(fine.position, 1e-12);
  EXPECT_GT(coarse.velocity / fine.velocity, 3.0) << m.name << " " << coarse.velocity << " -> " << fine.velocity;
  EXPECT_GT(coarse.acceleration / fine.acceleration, 1.6)
      << m.name << " " << coarse.acceleration << " -> " << fine.acceleration;
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, MotionFamily, ::testing::Values(0, 1, 2, 3),
                         [](const auto& info) { return test::familyTestName(info.param); });

TEST(Motion, TrajectoryReportsUnreachableSamples) {
  const Model m = test::rss6();
  std::vector<double> times;
  std::vector<Pose> poses;
  for (int k = 0; k < 10; ++k) {
    times.push_back(0.1 * k);
    Pose p = m.home;
    p[kZ] += 0.001 * k;
    if (k == 4 || k == 7) p[kZ] += 1.0;  // far out of reach
    poses.push_back(p);
  }
  const ActuatorTrajectory at = actuatorTrajectory(m, times, poses);
  EXPECT_EQ(at.unreachable_samples, (std::vector<int>{4, 7}));
  // Reachable samples still carry their IK.
  for (int k : {0, 1, 2, 9}) {
    const VecN q = ik(m, poses[k]);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(at.position(k, i), q[i], 1e-12);
  }
}

TEST(Motion, ActuatorMotionFailsWhereALegCannotClose) {
  const Model m = test::rss6();
  VecN q, qd, qdd;
  Pose p = m.home;
  p[kZ] += 1.0;
  EXPECT_FALSE(actuatorMotion(m, p, Twist::Zero(), Twist::Zero(), q, qd, qdd));
}

}  // namespace
}  // namespace stewart
