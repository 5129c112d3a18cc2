#include "engine/kinematics/workspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "tests/engine/test_models.hpp"

namespace stewart {
namespace {

using test::deg;

WorkspaceGrid makeGrid(std::array<double, 3> lo, std::array<double, 3> hi, std::array<int, 3> n) {
  WorkspaceGrid g;
  g.lower = lo;
  g.upper = hi;
  g.counts = n;
  return g;
}

double gridCoordinate(const WorkspaceGrid& g, int axis, int i) {
  if (g.counts[axis] == 1) return g.lower[axis];
  return g.lower[axis] + (g.upper[axis] - g.lower[axis]) * i / (g.counts[axis] - 1);
}

// Checks a workspace result point by point against inverseKinematics.
void checkAgainstIk(const Model& m, const WorkspaceResult& w, bool position, const Vec3& fixed) {
  const WorkspaceGrid& g = w.grid;
  ASSERT_EQ(static_cast<std::int64_t>(w.reachable.size()),
            static_cast<std::int64_t>(g.counts[0]) * g.counts[1] * g.counts[2]);
  std::int64_t count = 0;
  std::array<std::int64_t, 7> kinds{};
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  int mismatches = 0;
  for (int k = 0; k < g.counts[2]; ++k)
    for (int j = 0; j < g.counts[1]; ++j)
      for (int i = 0; i < g.counts[0]; ++i) {
        const std::array<double, 3> c{gridCoordinate(g, 0, i), gridCoordinate(g, 1, j), gridCoordinate(g, 2, k)};
        const auto pt = w.point(i, j, k);
        for (int a = 0; a < 3; ++a) ASSERT_NEAR(pt[a], c[a], 1e-12);
        const Pose pose = position ? makePose(c[0], c[1], c[2], fixed[0], fixed[1], fixed[2])
                                   : makePose(fixed[0], fixed[1], fixed[2], c[0], c[1], c[2]);
        const IkResult r = inverseKinematics(m, pose);
        const bool ok = r.withinLimits();
        if (ok != (w.reachable[w.index(i, j, k)] != 0) && ++mismatches <= 5)
          ADD_FAILURE() << m.name << ": grid point " << i << "," << j << "," << k << " (" << c[0] << ", " << c[1]
                        << ", " << c[2] << ") flagged " << int(w.reachable[w.index(i, j, k)]) << " but IK says " << ok;
        if (ok) {
          ++count;
          for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
        }
        std::set<int> seen;
        for (const auto& v : r.violations) seen.insert(static_cast<int>(v.kind));
        if (!r.reachable) seen.insert(static_cast<int>(LimitViolation::Kind::Unreachable));
        for (int s : seen) ++kinds[s];
      }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(w.reachable_count, count);
  double cell = 1.0;
  int dim = 0;
  for (int a = 0; a < 3; ++a)
    if (g.counts[a] > 1) {
      cell *= (g.upper[a] - g.lower[a]) / (g.counts[a] - 1);
      ++dim;
    }
  EXPECT_EQ(w.measure_dimension, dim);
  EXPECT_NEAR(w.measure, count * cell, 1e-12 * std::max(1.0, count * cell));
  for (int s = 0; s < 7; ++s) EXPECT_EQ(w.violation_counts[s], kinds[s]) << "kind " << s;
  if (count > 0)
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(w.reachable_lower[a], lo[a], 1e-12);
      EXPECT_NEAR(w.reachable_upper[a], hi[a], 1e-12);
    }
}

TEST(Workspace, HexapodPositionWorkspaceAgreesWithIk) {
  const Model m = test::regularHexapod();
  const Vec3 rpy(deg(3), -deg(2), deg(5));
  const WorkspaceGrid g = makeGrid({-0.8, -0.8, 1.3}, {0.8, 0.8, 2.9}, {15, 15, 15});
  std::vector<double> progress;
  const WorkspaceResult w = positionWorkspace(m, rpy, g, [&](double f) { progress.push_back(f); });
  EXPECT_EQ(w.mode, WorkspaceResult::Mode::Position);
  EXPECT_LT((w.fixed - rpy).norm(), 1e-15);
  checkAgainstIk(m, w, true, rpy);
  // Both reachable and unreachable points exist on this grid.
  EXPECT_GT(w.reachable_count, 50);
  EXPECT_LT(w.reachable_count, 15 * 15 * 15 - 50);
  EXPECT_EQ(w.measure_dimension, 3);
  ASSERT_FALSE(progress.empty());
  for (std::size_t i = 0; i < progress.size(); ++i) {
    EXPECT_GE(progress[i], 0.0);
    EXPECT_LE(progress[i], 1.0);
    if (i > 0) {
      EXPECT_GE(progress[i], progress[i - 1]);
    }
  }
}

TEST(Workspace, Rss6PositionWorkspaceAgreesWithIk) {
  const Model m = test::rss6();
  const WorkspaceGrid g = makeGrid({-0.06, -0.06, 0.06}, {0.06, 0.06, 0.19}, {15, 15, 15});
  const WorkspaceResult w = positionWorkspace(m, Vec3::Zero(), g);
  checkAgainstIk(m, w, true, Vec3::Zero());
  EXPECT_GT(w.reachable_count, 20);
  EXPECT_GT(w.violation_counts[static_cast<int>(LimitViolation::Kind::Unreachable)], 0);
}

TEST(Workspace, HexapodOrientationWorkspaceAgreesWithIk) {
  const Model m = test::irregularHexapod();
  const Vec3 position(0.05, -0.05, 2.0);
  const WorkspaceGrid g = makeGrid({-deg(40), -deg(40), -deg(60)}, {deg(40), deg(40), deg(60)}, {15, 15, 15});
  const WorkspaceResult w = orientationWorkspace(m, position, g);
  EXPECT_EQ(w.mode, WorkspaceResult::Mode::Orientation);
  EXPECT_LT((w.fixed - position).norm(), 1e-15);
  checkAgainstIk(m, w, false, position);
  EXPECT_GT(w.reachable_count, 50);
  EXPECT_LT(w.reachable_count, 15 * 15 * 15 - 50);
}

TEST(Workspace, LiftOrientationWorkspaceAgreesWithIk) {
  const Model m = test::lift();
  const Vec3 position(0, 0, m.home[kZ]);
  const WorkspaceGrid g = makeGrid({-deg(30), -deg(30), 0}, {deg(30), deg(30), 0}, {15, 15, 1});
  const WorkspaceResult w = orientationWorkspace(m, position, g);
  checkAgainstIk(m, w, false, position);
  EXPECT_EQ(w.measure_dimension, 2);
  EXPECT_GT(w.reachable_count, 10);
}

TEST(Workspace, LiftPositionWorkspaceIsOneDimensionalAndLiftsMoreThanPaper) {
  const Model m = test::lift();
  const WorkspaceGrid g = makeGrid({0, 0, 0.0}, {0, 0, 1.2}, {1, 1, 241});
  const WorkspaceResult w = positionWorkspace(m, Vec3::Zero(), g);
  checkAgainstIk(m, w, true, Vec3::Zero());
  EXPECT_EQ(w.measure_dimension, 1);
  ASSERT_GT(w.reachable_count, 0);
  const double extent = w.reachable_upper[2] - w.reachable_lower[2];
  // Paper 002 lifts 425.5 mm; this geometry spans about 0.55 m between the arm limits.
  EXPECT_GT(extent, 0.4255);
  EXPECT_NEAR(w.measure, w.reachable_count * 0.005, 1e-12);
  // Analytic extent from the arm range -60..75 deg: z(q) = r sin q + sqrt(d^2 - (rp - rb + r cos q)^2).
  auto z_of = [](double q) {
    const double h = 0.25 - 0.35 + 0.30 * std::cos(q);
    return 0.30 * std::sin(q) + std::sqrt(0.55 * 0.55 - h * h);
  };
  EXPECT_NEAR(w.reachable_lower[2], z_of(deg(-60)), 0.0051);
  EXPECT_NEAR(w.reachable_upper[2], z_of(deg(75)), 0.0051);

  // The automatic grid of the lift varies z only.
  const WorkspaceGrid ag = automaticPositionGrid(m, Vec3::Zero(), 31);
  EXPECT_EQ(ag.counts[0], 1);
  EXPECT_EQ(ag.counts[1], 1);
  EXPECT_EQ(ag.counts[2], 31);
  EXPECT_LE(ag.lower[2], z_of(deg(-60)));
  EXPECT_GE(ag.upper[2], z_of(deg(75)));
  const WorkspaceResult aw = positionWorkspace(m, Vec3::Zero(), ag);
  EXPECT_EQ(aw.measure_dimension, 1);
  EXPECT_GT(aw.reachable_upper[2] - aw.reachable_lower[2], 0.4255);
  const WorkspaceGrid og = automaticOrientationGrid(m, Vec3(0, 0, m.home[kZ]), 11);
  EXPECT_EQ(og.counts[0], 11);
  EXPECT_EQ(og.counts[1], 11);
  EXPECT_EQ(og.counts[2], 1);
}

// The workspace's own fixed-coordinate check is as tight as the IK report's:
// lift positions 2 um off its fixed x are not reachable.
TEST(Workspace, Issue14Case12_FixedCoordinatesOffByMicronsAreNotReachable) {
  const Model m = test::lift();
  const WorkspaceGrid g = makeGrid({-2e-6, 0, m.home[kZ] - 0.01}, {2e-6, 0, m.home[kZ] + 0.01}, {3, 1, 5});
  const WorkspaceResult w = positionWorkspace(m, Vec3::Zero(), g);
  checkAgainstIk(m, w, true, Vec3::Zero());
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(w.reachable[w.index(0, 0, k)], 0) << k;
    EXPECT_EQ(w.reachable[w.index(2, 0, k)], 0) << k;
    EXPECT_NE(w.reachable[w.index(1, 0, k)], 0) << k;  // x = 0 exactly
  }
  EXPECT_EQ(w.violation_counts[static_cast<int>(LimitViolation::Kind::FixedCoordinate)], 10);
}

struct AutoCase {
  friend void PrintTo(const AutoCase& c, std::ostream* os) { *os << "family " << c.family; }
  int family;  // index into test::allFamilies()
  double xy, z_lo, z_hi, angle;
};

class AutomaticGrid : public ::testing::TestWithParam<AutoCase> {};

TEST_P(AutomaticGrid, EnclosesReachablePositionsAndOrientations) {
  const AutoCase c = GetParam();
  const Model m = test::allFamilies()[c.family];
  std::mt19937_64 rng(17 + c.family);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto is_free = [&](int i) { return m.free_coordinates[i]; };

  const Vec3 rpy = Vec3::Zero();
  const WorkspaceGrid pg = automaticPositionGrid(m, rpy, 9);
  // Worst excursion of a reachable sample outside the box, per axis.
  auto outside = [](double v, double lo, double hi) { return std::max({0.0, lo - v, v - hi}); };
  int reachable = 0;
  std::array<double, 3> worst{};
  std::array<Pose, 3> worst_pose{};
  for (int s = 0; s < 3000; ++s) {
    Pose p = makePose(is_free(kX) ? c.xy * (2 * u(rng) - 1) : 0.0, is_free(kY) ? c.xy * (2 * u(rng) - 1) : 0.0,
                      c.z_lo + (c.z_hi - c.z_lo) * u(rng), 0, 0, 0);
    if (!inverseKinematics(m, p).withinLimits()) continue;
    ++reachable;
    for (int a = 0; a < 3; ++a) {
      const double o = outside(p[a], pg.lower[a], pg.upper[a]);
      if (o > worst[a]) worst[a] = o, worst_pose[a] = p;
    }
  }
  for (int a = 0; a < 3; ++a)
    EXPECT_LE(worst[a], 1e-12) << m.name << ": reachable position outside the automatic grid on axis " << a << " by "
                               << worst[a] << " (grid " << pg.lower[a] << " .. " << pg.upper[a] << "), pose "
                               << worst_pose[a].transpose();
  EXPECT_GT(reachable, 20) << m.name << ": sample box too wide";
  for (int a = 0; a < 3; ++a) EXPECT_EQ(pg.counts[a], is_free(a) ? 9 : 1) << m.name;
  // The padded box is not absurdly loose: a grid on it finds reachable points.
  const WorkspaceResult pw = positionWorkspace(m, rpy, pg);
  EXPECT_GT(pw.reachable_count, 0);

  const Vec3 position = m.home.head<3>();
  const WorkspaceGrid og = automaticOrientationGrid(m, position, 9);
  reachable = 0;
  worst = {};
  for (int s = 0; s < 3000; ++s) {
    Pose p = makePose(position[0], position[1], position[2], 0, 0, 0);
    for (int a = 3; a < 6; ++a)
      if (is_free(a)) p[a] = c.angle * (2 * u(rng) - 1);
    if (!inverseKinematics(m, p).withinLimits()) continue;
    ++reachable;
    for (int a = 0; a < 3; ++a) {
      const double o = outside(p[3 + a], og.lower[a], og.upper[a]);
      if (o > worst[a]) worst[a] = o, worst_pose[a] = p;
    }
  }
  for (int a = 0; a < 3; ++a)
    EXPECT_LE(worst[a], 1e-12) << m.name << ": reachable orientation outside the automatic grid on angle " << a
                               << " by " << worst[a] << " rad (grid " << og.lower[a] << " .. " << og.upper[a]
                               << "), pose " << worst_pose[a].transpose();
  EXPECT_GT(reachable, 20) << m.name;
  for (int a = 0; a < 3; ++a) EXPECT_EQ(og.counts[a], is_free(3 + a) ? 9 : 1) << m.name;
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, AutomaticGrid,
                         ::testing::Values(AutoCase{0, 1.2, 1.0, 3.2, deg(80)}, AutoCase{1, 1.2, 1.0, 3.2, deg(80)},
                                           AutoCase{2, 0.08, 0.03, 0.25, deg(25)}, AutoCase{3, 0.0, 0.0, 1.2, deg(60)}),
                         [](const auto& info) { return test::familyTestName(info.param.family); });

}  // namespace
}  // namespace stewart
