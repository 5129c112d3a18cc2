#include "engine/control/actuator_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/engine/test_models.hpp"

namespace stewart {
namespace {

// Regular hexapod: 20 kN, derated to zero at 0.6 m/s.
TEST(ActuatorModel, LinearActuatorIsForceLimitedAtStandstill) {
  const Model m = test::regularHexapod();
  ActuatorDriveState state;
  EXPECT_FALSE(commandsMotorTorque(m));
  DeliveredEffort e = deliverEffort(m, 0, 25000.0, 0.0, 0.0, state);
  EXPECT_EQ(e.limited, 20000.0);
  EXPECT_EQ(e.delivered, 20000.0);
  EXPECT_TRUE(e.saturated);
  e = deliverEffort(m, 0, -1234.5, 0.0, 0.0, state);
  EXPECT_EQ(e.delivered, -1234.5);
  EXPECT_FALSE(e.saturated);
}

TEST(ActuatorModel, ForceInTheDirectionOfMotionIsDeratedWithSpeed) {
  const Model m = test::regularHexapod();
  ActuatorDriveState state;
  // At half the maximum speed half the force is left: 20 kN (1 - 0.3 / 0.6).
  DeliveredEffort e = deliverEffort(m, 2, 15000.0, 0.3, 0.0, state);
  EXPECT_NEAR(e.limited, 10000.0, 1e-9);
  EXPECT_TRUE(e.saturated);
  EXPECT_NEAR(e.power, 10000.0 * 0.3, 1e-9);
  EXPECT_EQ(e.motor_speed, 0.3);
  e = deliverEffort(m, 2, -15000.0, -0.45, 0.0, state);
  EXPECT_NEAR(e.limited, -5000.0, 1e-9);
  // Braking (effort against the motion) keeps the full force.
  e = deliverEffort(m, 2, -15000.0, 0.3, 0.0, state);
  EXPECT_EQ(e.limited, -15000.0);
  EXPECT_FALSE(e.saturated);
  EXPECT_NEAR(e.power, -15000.0 * 0.3, 1e-9);
  // At or above the maximum speed nothing is left in the direction of motion.
  EXPECT_EQ(deliverEffort(m, 2, 100.0, 0.7, 0.0, state).limited, 0.0);
  const CommandRange range = commandRange(m, 2, 0.6);
  EXPECT_EQ(range.max, 0.0);
  EXPECT_EQ(range.min, -20000.0);
}

TEST(ActuatorModel, ZeroMaxForceMeansUnlimited) {
  Model m = test::regularHexapod();
  m.actuator_limits[1].max_force = 0.0;
  ActuatorDriveState state;
  const DeliveredEffort e = deliverEffort(m, 1, 1e7, 5.0, 0.0, state);
  EXPECT_EQ(e.delivered, 1e7);
  EXPECT_FALSE(e.saturated);
}

// The lift's drive with no break-away decay: the delivered arm torque is
// M = T k_p eta - M_0 sgn(qdot) - (D_w k_p^2 + D_R) qdot (paper 002, eq. 3),
// checked against the formula written out here.
TEST(ActuatorModel, LiftDriveDeliversTheGearedTorqueLessFriction) {
  Model m = test::lift();
  m.lift_drive->breakaway_decay_time = 0.0;
  const LiftDrive& d = *m.lift_drive;
  EXPECT_TRUE(commandsMotorTorque(m));
  ActuatorDriveState state;
  const double rate = 0.5;  // rad/s at the arm: motor at 40 rad/s of 314
  const DeliveredEffort e = deliverEffort(m, 1, 1.5, rate, 0.3, state);
  const double expected = 1.5 * d.gear_ratio * d.efficiency - d.breakaway_torque -
                          (d.motor_viscous * d.gear_ratio * d.gear_ratio + d.arm_viscous) * rate;
  EXPECT_NEAR(e.delivered, expected, 1e-12 * std::abs(expected));
  EXPECT_EQ(e.limited, 1.5);
  EXPECT_NEAR(e.motor_speed, d.gear_ratio * rate, 1e-12);
  EXPECT_NEAR(e.power, 1.5 * d.gear_ratio * rate, 1e-12);
  EXPECT_FALSE(e.saturated);
}

TEST(ActuatorModel, LiftMotorTorqueIsLimitedAndDeratedAtTheMotor) {
  const Model m = test::lift();
  const LiftDrive& d = *m.lift_drive;
  ActuatorDriveState state;
  // Standstill: the full 3.2 N m.
  EXPECT_EQ(deliverEffort(m, 0, 10.0, 0.0, 0.0, state).limited, d.motor_max_torque);
  // Motor at 157 rad/s = half of 314: 1.6 N m left in the direction of motion.
  const double rate = 0.5 * d.motor_max_speed / d.gear_ratio;
  const DeliveredEffort e = deliverEffort(m, 0, 10.0, rate, 0.1, state);
  EXPECT_NEAR(e.limited, 0.5 * d.motor_max_torque, 1e-12);
  EXPECT_TRUE(e.saturated);
  EXPECT_NEAR(deliverEffort(m, 0, -10.0, rate, 0.2, state).limited, -d.motor_max_torque, 0.0);
}

// commandForEffort inverts deliverEffort exactly below the limits, for both
// drive kinds, over a sequence of rates that starts the lift's break-away
// decay (the state deliverEffort updates is the one commandForEffort reads).
TEST(ActuatorModel, CommandForEffortInvertsDeliverEffort) {
  for (const Model& m : {test::regularHexapod(), test::rss6(), test::lift()}) {
    SCOPED_TRACE(m.name);
    // Rates well below the speed limits, efforts below the derated limits.
    const double scale = m.isRotary() ? 0.05 : 0.3;
    const double effort_scale = commandsMotorTorque(m) ? 50.0 : 0.2 * m.actuator_limits[0].max_force;
    ActuatorDriveState state;
    double worst = 0.0;
    for (int k = 0; k < 200; ++k) {
      const double t = 1e-3 * k;
      const double rate = scale * std::sin(0.07 * k) * (k < 20 ? 0.0 : 1.0);
      const double effort = effort_scale * std::cos(0.05 * k);
      const ActuatorDriveState before = state;
      const double command = commandForEffort(m, 0, effort, rate, t, state);
      EXPECT_EQ(state.breakaway.moving, before.breakaway.moving);  // the inverse leaves the state alone
      const DeliveredEffort e = deliverEffort(m, 0, command, rate, t, state);
      ASSERT_FALSE(e.saturated) << "k = " << k;
      worst = std::max(worst, std::abs(e.delivered - effort));
    }
    // Rounding only: a few ulps of the largest term (~1e3 N m or 4e3 N).
    EXPECT_LT(worst, 1e-9);
  }
}

}  // namespace
}  // namespace stewart
