// The motion envelope about home: excursions against a brute-force scan of
// the inverse kinematics, rates against a finite-difference Jacobian, and the
// example hexapod's yaw acceleration its notes quote.

#include "engine/kinematics/envelope.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/core/error.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/project/project.hpp"
#include "tests/test_support.hpp"

namespace stewart {
namespace {

using ::testing::HasSubstr;

Model example(const std::string& file) {
  return loadProject(test::exampleProject(file)).model;
}

// The last pose within the limits stepping out from home by `step`.
double scannedExcursion(const Model& model, int coordinate, int direction, double step) {
  double last = 0.0;
  for (int k = 1;; ++k) {
    Pose pose = model.home;
    pose[coordinate] += direction * k * step;
    if (!inverseKinematics(model, pose).withinLimits()) return direction * last;
    last = k * step;
  }
}

TEST(Envelope, ExcursionsMatchABruteForceScanWithinOnePercent) {
  for (const char* file : {"dlr_8dof.json", "organ_breathing.json", "stewart_lift.json"}) {
    SCOPED_TRACE(file);
    const Model model = example(file);
    const MotionEnvelope envelope = motionEnvelope(model);
    ASSERT_FALSE(envelope.dofs.empty());
    for (const DofEnvelope& d : envelope.dofs) {
      SCOPED_TRACE(d.coordinate);
      const double step = d.coordinate >= 3 ? 0.005 * std::numbers::pi / 180.0 : 5e-5;
      for (int direction : {+1, -1}) {
        const double reported = direction > 0 ? d.max : d.min;
        const double scanned = scannedExcursion(model, d.coordinate, direction, step);
        EXPECT_GT(direction * reported, 0.0);
        EXPECT_NEAR(reported, scanned, 0.01 * std::abs(scanned) + step);
        EXPECT_NE((direction > 0 ? d.max_limit : d.min_limit), "search bound");
      }
    }
  }
}

// Rates at home: the actuator limits over the Jacobian's column, here taken
// by central differences of the inverse kinematics.
TEST(Envelope, RatesAreTheActuatorLimitsOverTheJacobiansColumn) {
  for (const char* file : {"dlr_8dof.json", "organ_breathing.json"}) {
    SCOPED_TRACE(file);
    const Model model = example(file);
    const MotionEnvelope envelope = motionEnvelope(model, 1e-7, true);  // the actuators' rates alone
    for (const DofEnvelope& d : envelope.dofs) {
      const double h = 1e-6;
      Pose up = model.home, down = model.home;
      up[d.coordinate] += h;
      down[d.coordinate] -= h;
      VecN qu, qd;
      ASSERT_TRUE(actuatorCoordinates(model, up, qu));
      ASSERT_TRUE(actuatorCoordinates(model, down, qd));
      const VecN column = (qu - qd) / (2.0 * h);
      double velocity = INFINITY, acceleration = INFINITY;
      for (int i = 0; i < column.size(); ++i) {
        velocity = std::min(velocity, model.actuator_limits[i].max_velocity / std::abs(column[i]));
        acceleration = std::min(acceleration, model.actuator_limits[i].max_acceleration / std::abs(column[i]));
      }
      EXPECT_NEAR(d.max_velocity, velocity, 1e-6 * velocity) << d.coordinate;
      EXPECT_NEAR(d.max_acceleration, acceleration, 1e-6 * acceleration) << d.coordinate;
      EXPECT_GE(d.velocity_actuator, 0);
    }
  }
}

// The 8-DOF example's notes: 443 deg/s^2 of pure yaw at home from the 6 m/s^2
// legs, and about +-24 deg of yaw, limited by the stroke (the mechanism, its
// motion limits set aside).
TEST(Envelope, TheExampleHexapodMatchesItsNotes) {
  const MotionEnvelope envelope = motionEnvelope(example("dlr_8dof.json"), 1e-7, true);
  ASSERT_EQ(envelope.dofs.size(), 6u);
  const DofEnvelope& yaw = envelope.dofs[5];
  EXPECT_NEAR(yaw.max_acceleration * 180.0 / std::numbers::pi, 443.0, 0.5);
  EXPECT_NEAR(yaw.max * 180.0 / std::numbers::pi, 24.0, 0.05);
  EXPECT_NEAR(yaw.min, -yaw.max, 1e-6);
  EXPECT_THAT(yaw.max_limit, HasSubstr("stroke max"));
  EXPECT_NEAR(envelope.condition_number, 1.67, 0.005);
}

TEST(Envelope, AHomeOutsideTheLimitsHasNoEnvelope) {
  Model model = example("dlr_8dof.json");
  for (ActuatorLimits& l : model.actuator_limits) l.max = 1.9;  // home legs are 1.97 m
  EXPECT_THAT(test::errorOf([&] { motionEnvelope(model); }),
              HasSubstr("motion envelope: the home pose is not within the limits (leg 1 stroke"));
}

}  // namespace
}  // namespace stewart
