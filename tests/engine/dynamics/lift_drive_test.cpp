#include "engine/dynamics/lift_drive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/project/project.hpp"
#include "tests/engine/test_models.hpp"
#include "tests/test_data.hpp"

namespace stewart {
namespace {

LiftDrive drive() {
  return *test::lift().lift_drive;  // k_p 80, eta 0.85, D_w 2e-4, D_R 0.8, M_0 12 N m, 0.05 s
}

TEST(LiftDrive, ArmTorqueInvertsMotorLoad) {
  const LiftDrive d = drive();
  for (double M : {-250.0, -3.0, 0.0, 17.0, 420.0})
    for (double qd : {-1.2, -1e-3, -2e-4, 0.0, 3e-4, 0.02, 0.9})
      for (double M0 : {0.0, 4.5, 12.0}) {
        const LiftMotorLoad load = liftMotorLoad(d, M, qd, M0);
        EXPECT_NEAR(liftArmTorque(d, load.motor_torque, qd, M0), M, 1e-12 * (1.0 + std::abs(M)))
            << "M " << M << " qd " << qd << " M0 " << M0;
      }
}

TEST(LiftDrive, MotorLoadByHand) {
  const LiftDrive d = drive();
  // Moving well above standstill: the smooth sign is 1 to within 1e-300.
  const double M = 150.0, qd = 0.5, M0 = 7.0;
  const LiftMotorLoad load = liftMotorLoad(d, M, qd, M0);
  const double viscous = 2e-4 * 80.0 * 80.0 + 0.8;  // D_w k_p^2 + D_R
  const double T = (M + M0 + viscous * qd) / (80.0 * 0.85);
  EXPECT_NEAR(load.motor_torque, T, 1e-12);
  EXPECT_NEAR(load.motor_speed, 80.0 * qd, 1e-12);
  EXPECT_NEAR(load.power, T * 80.0 * qd, 1e-9);
  // Braking (arm torque against the motion): negative power.
  const LiftMotorLoad brake = liftMotorLoad(d, -150.0, qd, 0.0);
  EXPECT_LT(brake.power, 0.0);
  // Moving down: friction changes sign.
  EXPECT_NEAR(liftMotorLoad(d, M, -qd, M0).motor_torque, (M - M0 - viscous * qd) / (80.0 * 0.85), 1e-12);
}

TEST(LiftDrive, RpmConversion) {
  const LiftDrive d = drive();
  // 1 rad/s at the arm = 80 rad/s at the motor = 80 * 60 / (2 pi) rpm.
  const LiftMotorLoad load = liftMotorLoad(d, 0.0, 1.0, 0.0);
  EXPECT_NEAR(load.motor_speed_rpm, 80.0 * 60.0 / (2.0 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(load.motor_speed_rpm, 763.9437268410976, 1e-9);
  // One arm turn per minute = k_p motor turns per minute.
  EXPECT_NEAR(liftMotorLoad(d, 0.0, 2.0 * std::numbers::pi / 60.0, 0.0).motor_speed_rpm, 80.0, 1e-12);
}

TEST(LiftDrive, SmoothSignIsContinuousThroughStandstill) {
  const LiftDrive d = drive();
  const double M0 = 12.0;
  // Standstill: no friction torque from the smooth sign, and no jump either side.
  EXPECT_NEAR(liftMotorLoad(d, 100.0, 0.0, M0).motor_torque, 100.0 / (80.0 * 0.85), 1e-12);
  const double e = 1e-9;
  EXPECT_NEAR(liftMotorLoad(d, 100.0, e, M0).motor_torque, liftMotorLoad(d, 100.0, -e, M0).motor_torque, 1e-6);
  EXPECT_NEAR(liftArmTorque(d, 1.0, e, M0), liftArmTorque(d, 1.0, -e, M0), 1e-4);
  // At 5 standstill speeds the sign is tanh(5) = 0.99991.
  const double s = 1e-3;
  EXPECT_NEAR(liftArmTorque(d, 0.0, 5 * s, M0, s) + (2e-4 * 6400 + 0.8) * 5 * s, -M0 * std::tanh(5.0), 1e-12);
  // Another standstill speed scales the ramp.
  EXPECT_NEAR(liftArmTorque(d, 0.0, 0.05, M0, 0.1) + (2e-4 * 6400 + 0.8) * 0.05, -M0 * std::tanh(0.5), 1e-12);
}

TEST(LiftDrive, BreakawayDecaysAfterMotionStarts) {
  const LiftDrive d = drive();
  BreakawayState state;
  // Standstill: full M_0.
  EXPECT_EQ(breakawayFriction(d, state, 0.0, 0.3), 12.0);
  EXPECT_FALSE(state.moving);
  EXPECT_EQ(breakawayFriction(d, state, 5e-4, 0.4), 12.0);  // below the standstill speed
  EXPECT_FALSE(state.moving);
  // Motion starts at t = 1.0 s.
  EXPECT_NEAR(breakawayFriction(d, state, 0.2, 1.0), 12.0, 1e-12);
  EXPECT_TRUE(state.moving);
  EXPECT_EQ(state.motion_start_s, 1.0);
  EXPECT_NEAR(breakawayFriction(d, state, 0.3, 1.05), 12.0 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(breakawayFriction(d, state, -0.3, 1.2), 12.0 * std::exp(-4.0), 1e-12);  // either direction
  EXPECT_EQ(state.motion_start_s, 1.0);
  // Stops, then starts again at 2.0 s: break-away is back in full and decays anew.
  EXPECT_EQ(breakawayFriction(d, state, 0.0, 1.5), 12.0);
  EXPECT_FALSE(state.moving);
  EXPECT_NEAR(breakawayFriction(d, state, 0.1, 2.0), 12.0, 1e-12);
  EXPECT_NEAR(breakawayFriction(d, state, 0.1, 2.1), 12.0 * std::exp(-2.0), 1e-12);
  // Own standstill speed.
  BreakawayState s2;
  EXPECT_NEAR(breakawayFriction(d, s2, 0.05, 0.0, 0.1), 12.0, 0.0);
  EXPECT_FALSE(s2.moving);
}

TEST(LiftDrive, NoDecayTimeMeansNoDecay) {
  LiftDrive d = drive();
  d.breakaway_decay_time = 0.0;
  BreakawayState state;
  EXPECT_EQ(breakawayFriction(d, state, 0.5, 0.0), 12.0);
  EXPECT_EQ(breakawayFriction(d, state, 0.5, 10.0), 12.0);
  EXPECT_TRUE(state.moving);
}

TEST(LiftDrive, LiftProjectMotorTorqueHoldingItsLoad) {
  // The lift project at home, holding 40.3 kg: the motor torques are the arm
  // torques of the inverse dynamics through the drive at standstill.
  const Project p =
      loadProject(test::sourceDir() / "projects" / "stewart_lift.json", {"platform.masses.payload.mass=40.3"});
  ASSERT_TRUE(p.model.lift_drive.has_value());
  const LiftDrive& d = *p.model.lift_drive;
  PlatformMotion motion;
  motion.pose = p.model.home;
  const InverseDynamicsResult r = inverseDynamics(p.model, motion);
  ASSERT_TRUE(r.valid) << r.failure;
  for (int i = 0; i < 3; ++i) {
    const LiftMotorLoad load = liftMotorLoad(d, r.actuator_efforts[i], 0.0, d.breakaway_torque);
    EXPECT_NEAR(load.motor_torque, r.actuator_efforts[i] / (d.gear_ratio * d.efficiency), 1e-12);
    EXPECT_EQ(load.power, 0.0);
  }
}

}  // namespace
}  // namespace stewart
