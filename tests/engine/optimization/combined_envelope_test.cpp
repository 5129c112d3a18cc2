// Combined excursions (issue 16 part 2): each the largest move of one pose
// coordinate with the other five free, checked three ways on the example: it
// is at least the single-DOF excursion, the pose reported holds every limit
// by the independent inverse kinematics and is no further than its own
// value, no pose of a random scan of feasible poses goes beyond it, and on
// the mirror-symmetric example the y and roll excursions are symmetric (a
// local search from home alone found -683/+656 mm and -28.45/+27.98 deg).

#include "engine/optimization/combined_envelope.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/kinematics/kinematics.hpp"
#include "engine/project/project.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

Model example() {
  return loadProject(test::exampleProject("dlr_8dof.json")).model;
}

MotionEnvelope combined(const Model& model, bool mechanical) {
  MotionEnvelope e = motionEnvelope(model, 1e-7, mechanical);
  addCombinedExcursions(model, mechanical, e);
  return e;
}

TEST(CombinedEnvelope, MechanicalExcursionsHoldEveryLimitAndBeatSingleAndAScan) {
  const Model model = example();
  const MotionEnvelope e = combined(model, true);
  ASSERT_TRUE(e.combined_available) << e.combined_reason;
  Model mechanism = model;
  mechanism.motion_limits = MotionLimits{};
  // A scan of random poses in a box beyond every combined excursion.
  std::mt19937_64 rng(7);
  std::vector<std::uniform_real_distribution<double>> box;
  for (const DofEnvelope& d : e.dofs) box.emplace_back(1.2 * d.combined_min, 1.2 * d.combined_max);
  std::vector<double> scan_min(6, 0.0), scan_max(6, 0.0);
  int feasible = 0;
  for (int k = 0; k < 100000; ++k) {
    Pose p = model.home;
    for (int c = 0; c < 6; ++c) p[c] += box[c](rng);
    if (!inverseKinematics(mechanism, p).withinLimits()) continue;
    ++feasible;
    for (int c = 0; c < 6; ++c) {
      scan_min[c] = std::min(scan_min[c], p[c] - model.home[c]);
      scan_max[c] = std::max(scan_max[c], p[c] - model.home[c]);
    }
  }
  ASSERT_GT(feasible, 100);
  for (const DofEnvelope& d : e.dofs) {
    SCOPED_TRACE(poseCoordinateName(d.coordinate));
    const int c = d.coordinate;
    EXPECT_LE(d.combined_min, d.min + 1e-6);
    EXPECT_GE(d.combined_max, d.max - 1e-6);
    EXPECT_LE(d.combined_min, scan_min[c]) << "a scanned pose went further";
    EXPECT_GE(d.combined_max, scan_max[c]) << "a scanned pose went further";
    for (const Pose* p : {&d.combined_min_pose, &d.combined_max_pose})
      EXPECT_TRUE(inverseKinematics(mechanism, *p).withinLimits()) << p->transpose();
    EXPECT_NEAR(d.combined_max_pose[c] - model.home[c], d.combined_max, 1e-12);
    EXPECT_NEAR(d.combined_min_pose[c] - model.home[c], d.combined_min, 1e-12);
    EXPECT_FALSE(d.combined_max_limit.empty());
    EXPECT_NE(d.combined_max_limit, "none found");
  }
  // The example's joint layout is symmetric about the base's xz plane: y and
  // roll go as far each way.
  for (int c : {kY, kRoll}) {
    const DofEnvelope& d = e.dofs[c];
    EXPECT_NEAR(-d.combined_min, d.combined_max, 1e-4 * d.combined_max) << poseCoordinateName(c);
  }
}

TEST(CombinedEnvelope, TheMotionLimitsBoundTheCombinedExcursions) {
  const Model model = example();
  const MotionEnvelope e = combined(model, false);
  ASSERT_TRUE(e.combined_available);
  const MotionLimits& ml = model.motion_limits;
  for (const DofEnvelope& d : e.dofs) {
    SCOPED_TRACE(poseCoordinateName(d.coordinate));
    EXPECT_GE(d.combined_min, ml.min[d.coordinate] - 1e-9);
    EXPECT_LE(d.combined_max, ml.max[d.coordinate] + 1e-9);
    EXPECT_LE(d.combined_min, d.min + 1e-6);
    EXPECT_GE(d.combined_max, d.max - 1e-6);
    EXPECT_TRUE(inverseKinematics(model, d.combined_max_pose).withinLimits());
  }
}

TEST(CombinedEnvelope, OtherFamiliesSayWhyThereIsNone) {
  const Model lift = loadProject(test::exampleProject("stewart_lift.json")).model;
  MotionEnvelope e = motionEnvelope(lift, 1e-7, true);
  addCombinedExcursions(lift, true, e);
  EXPECT_FALSE(e.combined_available);
  EXPECT_NE(e.combined_reason.find("6-UPS"), std::string::npos);
  EXPECT_TRUE(std::isnan(e.dofs.front().combined_max));
}

}  // namespace
}  // namespace stewart
