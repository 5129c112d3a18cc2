#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "engine/kinematics/kinematics.hpp"
#include "engine/project/project.hpp"
#include "tests/engine/test_models.hpp"
#include "tests/test_data.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using test::deg;

// Largest coordinate difference, angles wrapped (m and rad).
double poseDistance(const Pose& a, const Pose& b) {
  double d = 0.0;
  for (int i = 0; i < 3; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  for (int i = 3; i < 6; ++i) d = std::max(d, std::abs(wrapAngle(a[i] - b[i])));
  return d;
}

// Same rotation and position (robust to rpy ambiguities).
double frameDistance(const Pose& a, const Pose& b) {
  return std::max((a.head<3>() - b.head<3>()).cwiseAbs().maxCoeff(),
                  (rotationOf(a) - rotationOf(b)).cwiseAbs().maxCoeff());
}

VecN ikOrDie(const Model& m, const Pose& p) {
  VecN q;
  EXPECT_TRUE(actuatorCoordinates(m, p, q));
  return q;
}

// Random poses that pass every limit.
std::vector<Pose> reachablePoses(const Model& m, int count, std::uint64_t seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::vector<Pose> out;
  for (int tries = 0; tries < 100 * count && static_cast<int>(out.size()) < count; ++tries) {
    const Pose p = test::randomPoseNearHome(m, rng, scale);
    if (inverseKinematics(m, p).withinLimits()) out.push_back(p);
  }
  EXPECT_EQ(static_cast<int>(out.size()), count) << m.name << ": too few reachable random poses";
  return out;
}

Pose perturbed(const Model& m, const Pose& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // A few mm and degrees, scaled down for the small rss6.
  const double pos = m.family == Family::Rss6 ? 0.002 : 0.005;
  Pose g = p;
  for (int i = 0; i < 3; ++i) g[i] += pos * u(rng);
  for (int i = 3; i < 6; ++i) g[i] += deg(2) * u(rng);
  return test::restrictToFree(m, g);
}

TEST(Fk, StatusNames) {
  EXPECT_STREQ(fkStatusName(FkStatus::Converged), "converged");
  EXPECT_STRNE(fkStatusName(FkStatus::MaxIterations), fkStatusName(FkStatus::Singular));
  EXPECT_STRNE(fkStatusName(FkStatus::Unreachable), fkStatusName(FkStatus::Converged));
}

TEST(Fk, HomeIsAFixedPoint) {
  for (const Model& m : test::allFamilies()) {
    const FkResult r = forwardKinematics(m, ikOrDie(m, m.home), m.home);
    EXPECT_EQ(r.status, FkStatus::Converged) << m.name;
    EXPECT_LT(poseDistance(r.pose, m.home), 1e-12) << m.name;
    EXPECT_LE(r.iterations, 1) << m.name;
    EXPECT_LE(r.residual, 1e-12) << m.name;
  }
}

class FkFamily : public ::testing::TestWithParam<int> {
 protected:
  Model model() const { return test::allFamilies()[GetParam()]; }
};

TEST_P(FkFamily, RoundTripFromHome) {
  const Model m = model();
  const auto poses = reachablePoses(m, 250, 100 + GetParam());
  int failures = 0;
  for (const Pose& p : poses) {
    const VecN q = ikOrDie(m, p);
    const FkResult r = forwardKinematics(m, q, m.home);
    const double err = poseDistance(r.pose, p);
    if (r.status != FkStatus::Converged || err > 1e-9) {
      if (++failures <= 5)
        ADD_FAILURE() << m.name << ": status " << fkStatusName(r.status) << " error " << err << " residual "
                      << r.residual << " iterations " << r.iterations << " pose " << p.transpose();
      continue;
    }
    EXPECT_LE(r.residual, 1e-9);
    // Fixed coordinates are exactly zero.
    for (int i = 0; i < 6; ++i)
      if (!m.free_coordinates[i]) {
        EXPECT_EQ(r.pose[i], 0.0);
      }
  }
  EXPECT_EQ(failures, 0) << m.name << " of " << poses.size();
}

TEST_P(FkFamily, RoundTripFromPerturbedTruth) {
  const Model m = model();
  const auto poses = reachablePoses(m, 250, 200 + GetParam(), 1.3);
  std::mt19937_64 rng(7);
  int failures = 0;
  for (const Pose& p : poses) {
    const VecN q = ikOrDie(m, p);
    const FkResult r = forwardKinematics(m, q, perturbed(m, p, rng));
    const double err = poseDistance(r.pose, p);
    if (r.status != FkStatus::Converged || err > 1e-9) {
      if (++failures <= 5)
        ADD_FAILURE() << m.name << ": status " << fkStatusName(r.status) << " error " << err << " residual "
                      << r.residual << " iterations " << r.iterations;
      continue;
    }
    // The reported residual is the true leg-closure error at the returned pose.
    VecN q2;
    ASSERT_TRUE(actuatorCoordinates(m, r.pose, q2));
    if (!m.isRotary()) {
      EXPECT_NEAR((q2 - q).cwiseAbs().maxCoeff(), r.residual, 1e-12);
    }
    EXPECT_LE(r.residual, 1e-12);
  }
  EXPECT_EQ(failures, 0) << m.name << " of " << poses.size();
}

TEST_P(FkFamily, TrackingASmoothTrajectoryTakesFewIterations) {
  const Model m = model();
  const Vec6 a = test::motionAmplitude(m);
  auto pose_at = [&](double t) {
    Pose p = m.home;
    for (int i = 0; i < 6; ++i) p[i] += 0.6 * a[i] * std::sin(0.7 * (i + 1) * t + 0.3 * i);
    return test::restrictToFree(m, p);
  };
  Pose previous = pose_at(0.0);
  long total_iterations = 0;
  int samples = 0;
  for (double t = 0.01; t <= 10.0; t += 0.01) {
    const Pose truth = pose_at(t);
    ASSERT_TRUE(inverseKinematics(m, truth).reachable) << "t=" << t;
    const FkResult r = forwardKinematics(m, ikOrDie(m, truth), previous);
    ASSERT_EQ(r.status, FkStatus::Converged) << m.name << " t=" << t;
    ASSERT_LT(poseDistance(r.pose, truth), 1e-9) << m.name << " t=" << t;
    total_iterations += r.iterations;
    ++samples;
    previous = r.pose;
  }
  const double mean = static_cast<double>(total_iterations) / samples;
  EXPECT_LE(mean, 4.0) << m.name;
  EXPECT_GE(mean, 1.0) << m.name;  // it does take Newton steps
}

// The residual after exactly `steps` Newton steps from `guess` (tolerance 0:
// no early stop), so the solver's step history can be read from outside.
double residualAfterSteps(const Model& m, const VecN& q, const Pose& guess, int steps) {
  FkOptions options;
  options.max_iterations = steps;
  options.tolerance = 0.0;
  return forwardKinematics(m, q, guess, options).residual;
}

// Near the solution Newton's method with the exact Jacobian squares the
// relative residual every step: rho_{k+1} <= C rho_k^2. A wrong sign or term
// in the Jacobian leaves a method that still converges, linearly (the mean
// tracking count above barely moves), and breaks this bound by orders of
// magnitude at small residuals.
TEST_P(FkFamily, Issue14Case12_NewtonConvergesQuadraticallyNearTheSolution) {
  const Model m = model();
  const double L = m.characteristic_length;
  const auto poses = reachablePoses(m, 40, 300 + GetParam(), 1.3);
  std::mt19937_64 rng(11);
  double worst = 0.0;
  int pairs = 0;
  for (const Pose& p : poses) {
    const VecN q = ikOrDie(m, p);
    const Pose guess = perturbed(m, p, rng);
    std::vector<double> rho;
    for (int k = 0; k <= 6; ++k) rho.push_back(residualAfterSteps(m, q, guess, k) / L);
    for (int k = 0; k + 1 < static_cast<int>(rho.size()); ++k) {
      // Only where rounding (1e-15 relative) does not bound the next residual.
      if (rho[k] > 1e-3 || rho[k] < 1e-7) continue;
      ++pairs;
      worst = std::max(worst, rho[k + 1] / (rho[k] * rho[k]));
    }
  }
  EXPECT_GT(pairs, 20) << "too few steps in the quadratic range";
  EXPECT_LT(worst, 100.0) << m.name << ": rho_{k+1} / rho_k^2 reached " << worst;
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, FkFamily, ::testing::Values(0, 1, 2, 3),
                         [](const auto& info) { return test::familyTestName(info.param); });

TEST(Fk, InconsistentLegLengthsDoNotConverge) {
  for (const Model& m : {test::regularHexapod(), test::irregularHexapod()}) {
    VecN q = VecN::Constant(6, 0.01);
    const FkResult r = forwardKinematics(m, q, m.home);
    EXPECT_NE(r.status, FkStatus::Converged) << m.name;
    EXPECT_GT(r.residual, 1e-3) << m.name;
    AssemblyModeOptions opt;
    opt.seeds = 300;
    EXPECT_TRUE(allAssemblyModes(m, q, opt).empty()) << m.name;
  }
}

// Leg lengths of a hexapod pose minus q: the closure residual, computed from
// the IK alone.
Vec6 hexapodResidual(const Model& m, const Pose& x, const VecN& q) {
  return ikOrDie(m, x) - q;
}

// The Newton step at x, from a central-difference Jacobian of the IK: an
// independent computation of what FK's first iteration tries.
Vec6 newtonStep(const Model& m, const Pose& x, const VecN& q) {
  Eigen::Matrix<double, 6, 6> J;
  for (int c = 0; c < 6; ++c) {
    Pose plus = x, minus = x;
    plus[c] += 1e-6;
    minus[c] -= 1e-6;
    J.col(c) = (ikOrDie(m, plus) - ikOrDie(m, minus)) / 2e-6;
  }
  return -J.partialPivLu().solve(hexapodResidual(m, x, q));
}

// From a guess 60 or 80 degrees of yaw away the full Newton step makes the
// closure worse; FK must then halve the step until the largest leg residual
// decreases (1/2 for the first guess, 1/8 for the second), and still reach
// the true pose. Removing the backtracking takes the full step; another
// factor takes another fraction of it.
TEST(Fk, Issue14Case12_AFarGuessBacktracksByHalvingTheStepAndConverges) {
  const Model m = test::regularHexapod();
  const Pose truth = makePose(0.05, -0.03, 2.0, deg(2), deg(-3), deg(4));
  const VecN q = ikOrDie(m, truth);
  struct Case {
    double yaw_offset_deg, dz;
    double expected_fraction;
  };
  for (const Case& c : {Case{60, -0.3, 0.5}, Case{80, 0.0, 0.125}}) {
    SCOPED_TRACE("yaw offset " + std::to_string(c.yaw_offset_deg) + " deg");
    Pose guess = truth;
    guess[kYaw] += deg(c.yaw_offset_deg);
    guess[kZ] += c.dz;
    const Vec6 step = newtonStep(m, guess, q);
    const double r0 = hexapodResidual(m, guess, q).cwiseAbs().maxCoeff();
    // The scenario: every longer step of the halving sequence fails to decrease the residual.
    for (double s = 1.0; s > 1.5 * c.expected_fraction; s *= 0.5)
      ASSERT_GE(hexapodResidual(m, guess + s * step, q).cwiseAbs().maxCoeff(), r0) << "step " << s;
    ASSERT_LT(hexapodResidual(m, guess + c.expected_fraction * step, q).cwiseAbs().maxCoeff(), r0);

    FkOptions one_step;
    one_step.max_iterations = 1;
    one_step.tolerance = 0.0;
    const Pose after = forwardKinematics(m, q, guess, one_step).pose;
    const Vec6 moved = after - guess;
    const double fraction = moved.dot(step) / step.squaredNorm();
    EXPECT_NEAR(fraction, c.expected_fraction, 1e-6);
    EXPECT_LT((moved - fraction * step).norm(), 1e-6 * step.norm()) << "not along the Newton direction";

    const FkResult r = forwardKinematics(m, q, guess);
    ASSERT_EQ(r.status, FkStatus::Converged) << fkStatusName(r.status);
    EXPECT_LT(poseDistance(r.pose, truth), 1e-9);
    // Every step decreased the largest residual.
    double previous = r0;
    for (int k = 1; k <= r.iterations; ++k) {
      const double now = residualAfterSteps(m, q, guess, k);
      EXPECT_LT(now, previous) << "step " << k;
      previous = now;
    }
  }
}

// Rotary platforms too. The old form of this check tried the rss6 with crank
// angles 90/-60 degrees alternating and asserted only if FK converged: those
// angles do close (FK converges to a pose that closes every leg), so it never
// tested a failure. Now both outcomes are asserted: the rss6's pose closes
// every leg, and arm angles of the lift that no pose closes (the all-modes
// search finds none) do not converge.
TEST(Fk, Issue14Case12_RotaryPlatformsConvergeOnlyWhereTheLegsClose) {
  const Model s = test::rss6();
  VecN q(6);
  q << deg(90), deg(-60), deg(90), deg(-60), deg(90), deg(-60);
  const FkResult r = forwardKinematics(s, q, s.home);
  ASSERT_EQ(r.status, FkStatus::Converged) << fkStatusName(r.status) << " residual " << r.residual;
  VecN q2;
  ASSERT_TRUE(actuatorCoordinates(s, r.pose, q2));
  EXPECT_LT((q2 - q).cwiseAbs().maxCoeff(), 1e-9);

  const Model l = test::lift();
  VecN ql(3);
  ql << deg(90), deg(-30), deg(75);  // one arm low, two high: more than the rods can span
  AssemblyModeOptions opt;
  opt.seeds = 600;
  ASSERT_TRUE(allAssemblyModes(l, ql, opt).empty()) << "the arm angles close after all: pick others";
  const FkResult rl = forwardKinematics(l, ql, l.home);
  EXPECT_NE(rl.status, FkStatus::Converged) << "residual " << rl.residual;
  EXPECT_GT(rl.residual, 1e-3);
}

TEST(Fk, AllModesOfIrregularHexapodRecoverTheTruePose) {
  const Model m = test::irregularHexapod();
  const Pose truth = makePose(0.06, -0.04, 2.1, deg(3), deg(-4), deg(5));
  const VecN q = ikOrDie(m, truth);
  AssemblyModeOptions opt;
  const auto modes = allAssemblyModes(m, q, opt);
  ASSERT_FALSE(modes.empty());
  // The true pose is the one nearest home, so it comes first.
  EXPECT_LT(frameDistance(modes.front().pose, truth), 1e-6) << modes.front().pose.transpose();
  bool found = false;
  for (const AssemblyMode& mode : modes) {
    found = found || frameDistance(mode.pose, truth) < 1e-6;
    EXPECT_LE(mode.residual, 1e-9);
    VecN q2;
    ASSERT_TRUE(actuatorCoordinates(m, mode.pose, q2));
    EXPECT_LT((q2 - q).cwiseAbs().maxCoeff(), 2e-9) << mode.pose.transpose();
    EXPECT_EQ(mode.within_limits, inverseKinematics(m, mode.pose).withinLimits());
  }
  EXPECT_TRUE(found);
  for (std::size_t i = 0; i < modes.size(); ++i)
    for (std::size_t j = i + 1; j < modes.size(); ++j)
      EXPECT_GT(frameDistance(modes[i].pose, modes[j].pose), opt.distance_tolerance) << i << " " << j;
  // A general 6-6 platform has at most 40 assembly modes; a 6-6 this close to
  // regular has more than the trivial pair (truth and mirror-like).
  EXPECT_LE(modes.size(), 40u);
  EXPECT_GE(modes.size(), 2u);
  // The search is deterministic for a fixed seed.
  const auto again = allAssemblyModes(m, q, opt);
  ASSERT_EQ(again.size(), modes.size());
  for (std::size_t i = 0; i < modes.size(); ++i) EXPECT_LT(frameDistance(again[i].pose, modes[i].pose), 1e-9);
}

// The README's figure (section Kinematics, and BM_AllAssemblyModesGeneral66):
// the general 6-6 platform made from the 8-DOF example's earlier, steeper
// hexapod by moving every joint up to 3 cm (seed 2024) has 16 real assembly
// modes, 8 mirror pairs through the base plane.
TEST(Fk, Issue14Case12_TheReadmesGeneral66PlatformHas16ModesIn8MirrorPairs) {
  Model m = test::steepHexapodExample().model;
  m.serial_axes.clear();
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> offset(-0.03, 0.03);
  for (Leg& leg : m.legs) {
    leg.base += Vec3(offset(rng), offset(rng), offset(rng));
    leg.platform += Vec3(offset(rng), offset(rng), offset(rng));
  }
  const VecN q = ikOrDie(m, m.home);
  const auto modes = allAssemblyModes(m, q);
  EXPECT_EQ(modes.size(), 16u);
  int above = 0;
  for (const AssemblyMode& a : modes) above += a.pose[kZ] > 0.0;
  EXPECT_EQ(above, 8);
}

TEST(Fk, MirrorModeOfRegularHexapod) {
  const Model m = test::regularHexapod();
  const Pose truth = makePose(0.05, -0.03, 2.0, deg(2), deg(-3), deg(4));
  // Reflecting through the base plane keeps every leg length (all joints lie in
  // z = 0): t -> M t, R -> M R M with M = diag(1, 1, -1), i.e. roll and pitch
  // change sign and yaw stays.
  const Pose mirror = makePose(truth[kX], truth[kY], -truth[kZ], -truth[kRoll], -truth[kPitch], truth[kYaw]);
  const VecN q = ikOrDie(m, truth);
  ASSERT_LT((ikOrDie(m, mirror) - q).cwiseAbs().maxCoeff(), 1e-12);

  AssemblyModeOptions all;
  all.upper_half_only = false;
  const auto modes = allAssemblyModes(m, q, all);
  auto contains = [](const std::vector<AssemblyMode>& v, const Pose& p) {
    return std::any_of(v.begin(), v.end(), [&](const AssemblyMode& a) { return frameDistance(a.pose, p) < 1e-6; });
  };
  EXPECT_TRUE(contains(modes, truth));
  EXPECT_TRUE(contains(modes, mirror));
  // Every upper mode has its mirror image.
  for (const AssemblyMode& a : modes) {
    const Pose p = a.pose;
    const Mat3 M = Vec3(1, 1, -1).asDiagonal();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = M * rotationOf(p) * M;
    T.translation() = Vec3(p[0], p[1], -p[2]);
    const Pose pm = poseFromTransform(T);
    EXPECT_TRUE(contains(modes, pm)) << "mirror of " << p.transpose() << " missing";
  }

  AssemblyModeOptions upper;
  upper.upper_half_only = true;
  const auto up = allAssemblyModes(m, q, upper);
  EXPECT_TRUE(contains(up, truth));
  EXPECT_FALSE(contains(up, mirror));
  for (const AssemblyMode& a : up) EXPECT_GT(a.pose[kZ], 0.0);
  const auto upper_count =
      std::count_if(modes.begin(), modes.end(), [](const AssemblyMode& a) { return a.pose[kZ] > 0; });
  EXPECT_EQ(static_cast<long>(up.size()), static_cast<long>(upper_count));
}

TEST(Fk, AllModesOfRotaryPlatformsContainTheTruePose) {
  for (const Model& m : {test::rss6(), test::lift()}) {
    Pose truth = m.home;
    truth[kZ] += 0.005;
    truth[kRoll] += deg(2);
    truth[kPitch] -= deg(1.5);
    const VecN q = ikOrDie(m, truth);
    AssemblyModeOptions opt;
    opt.seeds = 600;
    const auto modes = allAssemblyModes(m, q, opt);
    ASSERT_FALSE(modes.empty()) << m.name;
    EXPECT_LT(frameDistance(modes.front().pose, truth), 1e-6) << m.name;
    for (const AssemblyMode& a : modes) {
      EXPECT_LE(a.residual, 1e-9);
      for (int i = 0; i < 6; ++i)
        if (!m.free_coordinates[i]) {
          EXPECT_EQ(a.pose[i], 0.0) << m.name;
        }
    }
  }
}

// Leg lengths no pose can produce, so large that the closure errors lose every
// digit: the old test (the largest |r_i|, NaNs dropped, against 1e-12 m)
// reported such a solve as converged with residual 0.
TEST(Fk, Issue14Case09_ImpossibleHugeLegLengthsDoNotConverge) {
  for (const Model& m : {test::regularHexapod(), test::irregularHexapod()}) {
    VecN q = VecN::Constant(6, 2.0);
    q[0] = q[1] = 1e300;
    const FkResult r = forwardKinematics(m, q, m.home);
    EXPECT_NE(r.status, FkStatus::Converged) << m.name;
    EXPECT_FALSE(r.residual <= 1.0) << m.name << ": residual " << r.residual;  // a NaN residual fails too
  }
}

// Convergence is per leg and relative to the length it must reach: on a
// platform scaled up a million times the closure errors round at ~1e-10 m, so
// an absolute 1e-12 m is out of reach, while the scaled poses converge as the
// original ones do.
TEST(Fk, Issue14Case09_ConvergenceIsRelativeToTheLegLength) {
  Model big = test::regularHexapod();
  constexpr double kScale = 1e6;
  for (Leg& leg : big.legs) leg.base *= kScale, leg.platform *= kScale;
  big.home.head<3>() *= kScale;
  big.characteristic_length *= kScale;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int converged = 0;
  constexpr int kPoses = 40;
  for (int k = 0; k < kPoses; ++k) {
    Pose truth = big.home;
    for (int c = 0; c < 3; ++c) truth[c] += 0.05 * kScale * unit(rng);
    for (int c = 3; c < 6; ++c) truth[c] += deg(5) * unit(rng);
    const FkResult r = forwardKinematics(big, ikOrDie(big, truth), big.home);
    const bool found = (r.pose.head<3>() - truth.head<3>()).cwiseAbs().maxCoeff() < 1e-9 * kScale &&
                       (rotationOf(r.pose) - rotationOf(truth)).cwiseAbs().maxCoeff() < 1e-9;
    if (r.status == FkStatus::Converged && found) ++converged;
  }
  EXPECT_EQ(converged, kPoses);
}

}  // namespace
}  // namespace stewart
