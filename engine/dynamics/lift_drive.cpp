// The lift's drive after paper 002, eqs. 3-5, per arm in the arm-angle
// coordinate (lift_drive.hpp).

#include "engine/dynamics/lift_drive.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace stewart {

namespace {

// Smooth stand-in for sgn(qdot): continuous through standstill.
double smoothSign(double arm_velocity, double standstill_speed) {
  return std::tanh(arm_velocity / standstill_speed);
}

// Viscous coefficient at the arm: motor friction reflected through the gear plus the arm's own.
double armViscous(const LiftDrive& drive) {
  return drive.motor_viscous * drive.gear_ratio * drive.gear_ratio + drive.arm_viscous;
}

}  // namespace

double breakawayFriction(const LiftDrive& drive, BreakawayState& state, double arm_velocity, double time_s,
                         double standstill_speed) {
  if (std::abs(arm_velocity) <= standstill_speed) {
    state.moving = false;
    return drive.breakaway_torque;
  }
  if (!state.moving) {
    state.moving = true;
    state.motion_start_s = time_s;
  }
  if (drive.breakaway_decay_time <= 0.0) return drive.breakaway_torque;
  const double elapsed = std::max(0.0, time_s - state.motion_start_s);
  return drive.breakaway_torque * std::exp(-elapsed / drive.breakaway_decay_time);
}

LiftMotorLoad liftMotorLoad(const LiftDrive& drive, double arm_torque, double arm_velocity, double breakaway,
                            double standstill_speed) {
  LiftMotorLoad load;
  load.motor_speed = drive.gear_ratio * arm_velocity;
  load.motor_speed_rpm = load.motor_speed * 60.0 / (2.0 * std::numbers::pi);
  load.motor_torque =
      (arm_torque + breakaway * smoothSign(arm_velocity, standstill_speed) + armViscous(drive) * arm_velocity) /
      (drive.gear_ratio * drive.efficiency);
  load.power = load.motor_torque * load.motor_speed;
  return load;
}

double liftArmTorque(const LiftDrive& drive, double motor_torque, double arm_velocity, double breakaway,
                     double standstill_speed) {
  return motor_torque * drive.gear_ratio * drive.efficiency - breakaway * smoothSign(arm_velocity, standstill_speed) -
         armViscous(drive) * arm_velocity;
}

}  // namespace stewart
