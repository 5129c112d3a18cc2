#pragma once
// Actuator models between the controller and the mechanism: what effort an
// actuator can actually deliver, given its command, speed and state.
//
// Linear actuator (hexapod): force limited to +-max_force; speed limit by a
//   linear torque-speed-style derating, the available force falling to zero
//   at max_velocity (in the direction of motion), like a motor at its voltage
//   limit; stroke end stops are mechanical (Bullet).
// Servo or geared motor (6-RSS servos, lift arms): torque at the output limited
//   to +-max_force (ActuatorLimits::max_force holds N m for rotary actuators)
//   with the same speed derating at max_velocity; for the lift, the drive of
//   engine/dynamics/lift_drive.hpp: the controller commands motor torque,
//   saturated at motor_max_torque and derated towards motor_max_speed, and the
//   arm receives M = T_s k_p eta - M_0(t) sgn(qdot) - (D_w k_p^2 + D_R) qdot.

#include <vector>

#include "engine/dynamics/lift_drive.hpp"
#include "engine/model/model.hpp"

namespace stewart {

struct ActuatorDriveState {
  BreakawayState breakaway;  // lift arms only
};

struct DeliveredEffort {
  double command = 0.0;  // what the controller asked for, at the controller's side (N, N m, or motor N m for the lift)
  double limited = 0.0;  // after force/torque and speed limits, controller's side
  double delivered = 0.0;     // at the mechanism (N or N m at the crank/arm), friction included
  double motor_speed = 0.0;   // rad/s at the motor (lift), else the actuator rate
  double motor_torque = 0.0;  // N m at the motor (lift), else = limited
  double power = 0.0;         // W: limited x motor speed (lift) or limited x rate
  bool saturated = false;     // a force/torque or speed limit cut the command
};

// Whether the controller of actuator i commands motor torque through the lift
// drive (true for rss3_lift models with a drive) or the effort at the
// mechanism directly.
bool commandsMotorTorque(const Model& model);

// The range of commands [min, max] (controller's side) that actuator i can
// deliver at rate `rate` unchanged: +-max_force (+-motor_max_torque for the
// lift), the side in the direction of motion derated linearly to zero at
// max_velocity (motor_max_speed). A zero max_force means no limit at all (the
// speed derating needs a force to derate); +-infinity then.
struct CommandRange {
  double min = 0.0;
  double max = 0.0;
};
CommandRange commandRange(const Model& model, int actuator, double rate);

// The effort actuator i delivers for `command` at actuator rate `rate`
// (m/s or rad/s) at time t; updates the drive state (break-away friction).
DeliveredEffort deliverEffort(const Model& model, int actuator, double command, double rate, double time_s,
                              ActuatorDriveState& state);

// The controller-side command that delivers `effort` at the mechanism at
// `rate` (the inverse of deliverEffort without limits): used to turn the
// inverse dynamics into a feed-forward. Does not change the drive state.
double commandForEffort(const Model& model, int actuator, double effort, double rate, double time_s,
                        const ActuatorDriveState& state);

}  // namespace stewart
