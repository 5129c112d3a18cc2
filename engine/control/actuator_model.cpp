#include "engine/control/actuator_model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace stewart {
namespace {

// [-limit, +limit] with the side in the direction of `speed` derated linearly
// to zero at max_speed; braking (effort against the motion) keeps the full limit.
CommandRange deratedRange(double limit, double max_speed, double speed) {
  if (limit <= 0.0) {
    const double inf = std::numeric_limits<double>::infinity();
    return {-inf, inf};
  }
  double available = limit;
  if (max_speed > 0.0) available = std::clamp(limit * (1.0 - std::abs(speed) / max_speed), 0.0, limit);
  CommandRange range{-limit, limit};
  if (speed > 0.0) range.max = available;
  if (speed < 0.0) range.min = -available;
  return range;
}

const LiftDrive* liftDriveOf(const Model& model) {
  return commandsMotorTorque(model) ? &*model.lift_drive : nullptr;
}

}  // namespace

bool commandsMotorTorque(const Model& model) {
  return model.family == Family::Rss3Lift && model.lift_drive.has_value();
}

CommandRange commandRange(const Model& model, int actuator, double rate) {
  assert(actuator >= 0 && actuator < model.legCount());
  if (const LiftDrive* drive = liftDriveOf(model))
    return deratedRange(drive->motor_max_torque, drive->motor_max_speed, drive->gear_ratio * rate);
  const ActuatorLimits& limits = model.actuator_limits[actuator];
  return deratedRange(limits.max_force, limits.max_velocity, rate);
}

DeliveredEffort deliverEffort(const Model& model, int actuator, double command, double rate, double time_s,
                              ActuatorDriveState& state) {
  const CommandRange range = commandRange(model, actuator, rate);
  DeliveredEffort out;
  out.command = command;
  out.limited = std::clamp(command, range.min, range.max);
  out.saturated = out.limited != command;
  out.motor_torque = out.limited;
  if (const LiftDrive* drive = liftDriveOf(model)) {
    const double breakaway = breakawayFriction(*drive, state.breakaway, rate, time_s);
    out.delivered = liftArmTorque(*drive, out.limited, rate, breakaway);
    out.motor_speed = drive->gear_ratio * rate;
  } else {
    out.delivered = out.limited;
    out.motor_speed = rate;
  }
  out.power = out.motor_torque * out.motor_speed;
  return out;
}

double commandForEffort(const Model& model, int actuator, double effort, double rate, double time_s,
                        const ActuatorDriveState& state) {
  assert(actuator >= 0 && actuator < model.legCount());
  (void)actuator;  // every arm has the same drive
  const LiftDrive* drive = liftDriveOf(model);
  if (!drive) return effort;
  // The same break-away update deliverEffort will make, on a copy.
  BreakawayState breakaway = state.breakaway;
  const double friction = breakawayFriction(*drive, breakaway, rate, time_s);
  return liftMotorLoad(*drive, effort, rate, friction).motor_torque;
}

}  // namespace stewart
