#pragma once
// The 3-RSS lift's drive (paper 002, eqs. 3-5): servomotor, gearbox of ratio
// k_p and efficiency eta, viscous friction D_w at the motor and D_R at the arm,
// and a break-away friction M_0 at the arm that decays after motion starts.
// Per arm, with q the arm angle and T_s the motor torque:
//     M = T_s k_p eta - M_0(t) sgn(qdot) - (D_w k_p^2 + D_R) qdot
// is the torque the drive delivers to the arm. The inverse gives the motor
// torque a required arm torque needs. Motor speed = k_p qdot.
//
// sgn(qdot) is replaced by the smooth sign tanh(qdot / standstill_speed) in
// both directions (liftMotorLoad and liftArmTorque), so the break-away term
// passes through zero continuously at a reversal and a simulation stepping
// through standstill sees no discontinuity; above a few standstill_speed it
// is sgn(qdot) to within 2 exp(-2 |qdot| / standstill_speed). The two
// functions are exact inverses of each other for the same arguments.

#include "engine/model/model.hpp"

namespace stewart {

// Break-away friction state of one arm: when its current motion started.
struct BreakawayState {
  bool moving = false;
  double motion_start_s = 0.0;
};

// Magnitude [N m] of the break-away friction at time t: M_0 at standstill,
// decaying as M_0 exp(-(t - start) / decay_time) once the arm moves (|qdot|
// above `standstill_speed`); updates `state`. decay_time 0 = no decay.
double breakawayFriction(const LiftDrive& drive, BreakawayState& state, double arm_velocity, double time_s,
                         double standstill_speed = 1e-3);

struct LiftMotorLoad {
  double motor_speed = 0.0;  // rad/s at the motor shaft
  double motor_speed_rpm = 0.0;
  double motor_torque = 0.0;  // N m at the motor shaft
  double power = 0.0;         // W, motor torque x motor speed (negative when braking)
};

// Motor torque needed for the arm torque `arm_torque` [N m] at arm speed
// `arm_velocity` [rad/s] with break-away friction `breakaway` [N m] (from
// breakawayFriction): T_s = (M + M_0 tanh(qdot / standstill_speed) + (D_w k_p^2 + D_R) qdot) / (k_p eta).
// standstill_speed [rad/s] > 0, as in breakawayFriction.
LiftMotorLoad liftMotorLoad(const LiftDrive& drive, double arm_torque, double arm_velocity, double breakaway,
                            double standstill_speed = 1e-3);

// Arm torque [N m] the drive delivers for motor torque T_s (the forward form
// above, with the same smooth sign).
double liftArmTorque(const LiftDrive& drive, double motor_torque, double arm_velocity, double breakaway,
                     double standstill_speed = 1e-3);

}  // namespace stewart
