// The Cartesian envelope as project limits (platform.motion_limits, Model::
// MotionLimits): read in SI units, refused when it cannot hold at home, and
// honoured by the IK report, the workspace map and the motion envelope.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "engine/kinematics/envelope.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/workspace.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using json = nlohmann::json;
using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<LimitViolation> ofKind(const IkResult& r, LimitViolation::Kind kind) {
  std::vector<LimitViolation> out;
  for (const LimitViolation& v : r.violations)
    if (v.kind == kind) out.push_back(v);
  return out;
}

TEST(MotionLimits, TheExamplesEnvelopeIsReadInSiUnits) {
  const MotionLimits& ml = loadProject(test::exampleProject("dlr_8dof.json")).model.motion_limits;
  EXPECT_DOUBLE_EQ(ml.min[kX], -0.45);
  EXPECT_DOUBLE_EQ(ml.max[kZ], 0.35);
  EXPECT_DOUBLE_EQ(ml.max_velocity[kZ], 0.6);
  EXPECT_DOUBLE_EQ(ml.max[kYaw], 22.0 * kDeg);
  EXPECT_DOUBLE_EQ(ml.max_velocity[kRoll], 35.0 * kDeg);
  EXPECT_DOUBLE_EQ(ml.max_acceleration[kYaw], 400.0 * kDeg);
  EXPECT_DOUBLE_EQ(ml.max_condition_number, 3.0);
  // A coordinate given without a range stays unlimited in range.
  const MotionLimits rates_only =
      test::exampleWithMotionLimits({{"yaw", {{"max_velocity_deg", 30.0}}}}).model.motion_limits;
  EXPECT_FALSE(rates_only.rangeLimited(kYaw));
  EXPECT_FALSE(rates_only.anyRange());
  EXPECT_TRUE(rates_only.anyRate());
  EXPECT_FALSE(test::exampleWithMotionLimits(nullptr).model.motion_limits.any());
}

TEST(MotionLimits, BadBlocksNameTheFieldAndTheExpectation) {
  const auto error = [](const json& limits) { return test::errorOf([&] { test::exampleWithMotionLimits(limits); }); };
  EXPECT_THAT(error({{"x", {{"min", 0.1}}}}), HasSubstr("/platform/motion_limits/x/min"));
  EXPECT_THAT(error({{"x", {{"min", 0.1}}}}), HasSubstr("<= 0"));
  EXPECT_THAT(error({{"yaw", {{"max_deg", -2.0}}}}), HasSubstr("/platform/motion_limits/yaw/max_deg"));
  EXPECT_THAT(error({{"z", {{"max_velocity", 0.0}}}}), HasSubstr("/platform/motion_limits/z/max_velocity"));
  EXPECT_THAT(error({{"roll", {{"min", -0.2}}}}), HasSubstr("min_deg"));  // angles are given in degrees
  EXPECT_THAT(error({{"surge", {{"min", -0.2}}}}), HasSubstr("surge"));
  EXPECT_THAT(error({{"max_condition_number", 1.0}}), HasSubstr("/platform/motion_limits/max_condition_number"));
  // The lift moves in z, roll and pitch only.
  json lift = test::exampleDocument("stewart_lift.json");
  lift["platform"]["motion_limits"] = {{"x", {{"min", -0.1}}}};
  EXPECT_THAT(test::errorOf([&] { parseProject(lift, "lift.json", test::exampleProject("x").parent_path()); }),
              HasSubstr("cannot move in x"));
}

TEST(MotionLimits, ABoundTheHomePoseAlreadyBreaksIsRefused) {
  // The steep geometry sits at condition 3.67 at home: a bound of 3 cannot hold anywhere near it.
  const json doc = test::steepHexapodDocument();
  const std::string message = test::errorOf([&] {
    test::exampleWithMotionLimits({{"max_condition_number", 3.0}}, doc);
  });
  EXPECT_THAT(message, HasSubstr("/platform/motion_limits/max_condition_number"));
  EXPECT_THAT(message, HasSubstr("condition number 3.667"));
  EXPECT_NO_THROW(test::exampleWithMotionLimits({{"max_condition_number", 4.0}}, doc));
}

TEST(MotionLimits, IkReportsAPoseOutsideTheRangeAsAnOffsetFromHome) {
  const Model model = loadProject(test::exampleProject("dlr_8dof.json")).model;
  Pose pose = model.home;
  pose[kYaw] = 23.0 * kDeg;  // inside the stroke (+-24 deg), outside the motion limit (+-22 deg)
  const IkResult ik = inverseKinematics(model, pose);
  ASSERT_TRUE(ik.reachable);
  const auto range = ofKind(ik, LimitViolation::Kind::PoseRange);
  ASSERT_EQ(range.size(), 1u);
  EXPECT_EQ(range[0].index, kYaw);
  EXPECT_NEAR(range[0].value, 23.0 * kDeg, 1e-12);
  EXPECT_NEAR(range[0].limit, 22.0 * kDeg, 1e-12);
  EXPECT_THAT(range[0].describe(), HasSubstr("yaw 0.4014 rad (23.000 deg) from home above the motion limit max"));
  EXPECT_EQ(ik.violations.size(), 1u) << ik.violations.front().describe();
  // Without motion limits the same pose is fine.
  EXPECT_TRUE(inverseKinematics(test::exampleWithMotionLimits(nullptr).model, pose).withinLimits());
}

TEST(MotionLimits, IkReportsTheConditionBoundExactlyWhereTheJacobianExceedsIt) {
  // Random poses over the mechanical workspace: the violation is there if and
  // only if the Jacobian's condition number is above the bound.
  const Model model = test::exampleWithMotionLimits({{"max_condition_number", 2.2}}).model;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int above = 0, below = 0;
  for (int k = 0; k < 400; ++k) {
    Pose pose = model.home;
    for (int c = 0; c < 3; ++c) pose[c] += 0.4 * u(rng);
    for (int c = 3; c < 6; ++c) pose[c] += 20.0 * kDeg * u(rng);
    const IkResult ik = inverseKinematics(model, pose);
    if (!ik.reachable) continue;
    const double condition = analyzeJacobian(model, pose).condition_number;
    const auto found = ofKind(ik, LimitViolation::Kind::ConditionNumber);
    ASSERT_EQ(found.size(), condition > 2.2 ? 1u : 0u) << "condition " << condition;
    if (!found.empty()) {
      EXPECT_DOUBLE_EQ(found[0].value, condition);
    }
    (condition > 2.2 ? above : below) += 1;
  }
  EXPECT_GT(above, 20);  // both sides of the bound were visited
  EXPECT_GT(below, 20);
}

TEST(MotionLimits, TheWorkspaceMapCountsTheRangeAndTheBound) {
  const Model limited = test::exampleWithMotionLimits({{"x", {{"min", -0.205}, {"max", 0.205}}}}).model;
  WorkspaceGrid grid;
  grid.lower = {-0.5, 0.0, limited.home[kZ]};
  grid.upper = {0.5, 0.0, limited.home[kZ]};
  grid.counts = {101, 1, 1};
  const WorkspaceResult w = positionWorkspace(limited, Vec3::Zero(), grid);
  EXPECT_EQ(w.reachable_count, 41);  // x in [-0.205, 0.205] every 1 cm
  EXPECT_NEAR(w.reachable_lower[0], -0.2, 1e-12);
  EXPECT_NEAR(w.reachable_upper[0], 0.2, 1e-12);
  EXPECT_EQ(w.violation_counts[static_cast<int>(LimitViolation::Kind::PoseRange)], 60);
}

TEST(MotionLimits, TheEnvelopeEndsAtTheMotionLimitsAndTheMechanicalOneDoesNot) {
  const Model model = loadProject(test::exampleProject("dlr_8dof.json")).model;
  const MotionEnvelope limited = motionEnvelope(model);
  const MotionEnvelope mechanical = motionEnvelope(model, 1e-7, true);
  ASSERT_EQ(limited.dofs.size(), 6u);
  const DofEnvelope& yaw = limited.dofs[kYaw];
  EXPECT_NEAR(yaw.max, 22.0 * kDeg, 1e-6);
  EXPECT_EQ(yaw.max_limit, "yaw motion limit max");
  EXPECT_NEAR(yaw.max_acceleration, 400.0 * kDeg, 1e-9);
  EXPECT_EQ(yaw.acceleration_limit, "yaw motion limit");
  EXPECT_EQ(yaw.acceleration_actuator, -1);
  // The pitch acceleration limit (400 deg/s^2) lies above what the legs allow: the legs still bind.
  EXPECT_NEAR(limited.dofs[kPitch].max_acceleration, mechanical.dofs[kPitch].max_acceleration, 1e-9);
  EXPECT_EQ(limited.dofs[kPitch].acceleration_limit.rfind("leg ", 0), 0u);
  // The mechanism alone: +-24 deg of yaw and 443 deg/s^2, as without motion limits.
  EXPECT_NEAR(mechanical.dofs[kYaw].max, 24.01 * kDeg, 0.01 * kDeg);
  EXPECT_NEAR(mechanical.dofs[kYaw].max_acceleration / kDeg, 443.1, 0.1);
  const MotionEnvelope unlimited = motionEnvelope(test::exampleWithMotionLimits(nullptr).model);
  for (int c = 0; c < 6; ++c) {
    EXPECT_DOUBLE_EQ(unlimited.dofs[c].min, mechanical.dofs[c].min);
    EXPECT_DOUBLE_EQ(unlimited.dofs[c].max_velocity, mechanical.dofs[c].max_velocity);
  }
}

TEST(MotionLimits, TheConditionBoundEndsAnExcursion) {
  // z from home on the realistic geometry: raised, the legs steepen and the
  // condition number rises; the bound ends the excursion where it is reached.
  const Model model = test::exampleWithMotionLimits({{"max_condition_number", 1.8}}).model;
  const DofEnvelope z = motionEnvelope(model).dofs[kZ];
  ASSERT_TRUE(z.min_limit == "condition number bound" || z.max_limit == "condition number bound")
      << z.min_limit << " / " << z.max_limit;
  const double end = z.min_limit == "condition number bound" ? z.min : z.max;
  Pose at = model.home;
  at[kZ] += end;
  EXPECT_NEAR(analyzeJacobian(model, at).condition_number, 1.8, 1e-5);
}

}  // namespace
}  // namespace stewart
