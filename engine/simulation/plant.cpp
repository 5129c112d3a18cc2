#include "engine/simulation/plant.hpp"

#include <cmath>
#include <sstream>

#include "engine/core/error.hpp"
#include "engine/core/text_number.hpp"
#include "engine/simulation/closed_loop.hpp"

namespace stewart {
namespace {

void requireNonNegative(const char* field, double value, const char* unit) {
  if (!(std::isfinite(value) && value >= 0.0))
    throw InputError(std::string(field) + " is " + numberText(value) + ", expected a finite number >= 0 " + unit);
}

}  // namespace

const char* sensorSideName(SensorSide side) {
  return side == SensorSide::Drive ? "drive" : "joint";
}

bool Plant::ideal() const {
  return !payload_mass && !payload_com && coulomb_friction == 0.0 && viscous_friction == 0.0 && backlash == 0.0 &&
         dead_band == 0.0 && sensor.exact() && sensor.side == SensorSide::Joint && delay_s == 0.0 && !servo &&
         !cylinder;
}

Model plantModel(const Model& model, const Plant& plant) {
  Model out = model;
  if (plant.payload_mass) {
    // Same shape, different mass: the inertia about the centre of mass scales
    // with it.
    const double old_mass = out.payload.mass;
    if (old_mass > 0.0) out.payload.inertia *= *plant.payload_mass / old_mass;
    out.payload.mass = *plant.payload_mass;
  }
  if (plant.payload_com) out.payload.com = *plant.payload_com;
  if (plant.servo)
    for (LegInertia& leg : out.leg_inertia) leg.drive_inertia += hobbyServoReflectedInertia(*plant.servo);
  return out;
}

double playCrossingSpeed(const Model& model, int actuator) {
  const double v = model.actuator_limits[actuator].max_velocity;
  if (v > 0.0) return v;
  if (model.lift_drive && model.lift_drive->motor_max_speed > 0.0 && model.lift_drive->gear_ratio > 0.0)
    return model.lift_drive->motor_max_speed / model.lift_drive->gear_ratio;
  return 0.0;
}

void validatePlant(const Model& model, const Plant& plant, double step_s, bool servo_outer_loop) {
  const bool rotary = model.isRotary();
  const char* position = rotary ? "rad" : "m";
  if (plant.payload_mass) requireNonNegative("plant.payload.mass", *plant.payload_mass, "kg");
  if (plant.payload_com && !plant.payload_com->allFinite())
    throw InputError("plant.payload.com must be 3 finite numbers [m]");
  requireNonNegative("plant.friction.coulomb", plant.coulomb_friction, rotary ? "N m" : "N");
  requireNonNegative("plant.friction.viscous", plant.viscous_friction, rotary ? "N m s/rad" : "N s/m");
  requireNonNegative("plant.backlash", plant.backlash, position);
  requireNonNegative("plant.dead_band", plant.dead_band, "(controller-side command units)");
  requireNonNegative("plant.sensor.resolution", plant.sensor.resolution, position);
  requireNonNegative("plant.sensor.noise", plant.sensor.noise_rms, position);
  requireNonNegative("plant.delay", plant.delay_s, "s");
  const double nyquist = 0.5 / step_s;
  if (!plant.sensor.exact() && !(std::isfinite(plant.sensor.velocity_filter_hz) &&
                                 plant.sensor.velocity_filter_hz > 0.0 && plant.sensor.velocity_filter_hz <= nyquist))
    throw InputError("plant.sensor.velocity_filter is " + numberText(plant.sensor.velocity_filter_hz) +
                     " Hz, expected a cut-off in (0, " + numberText(nyquist) + "] Hz (half the " +
                     numberText(1.0 / step_s) + " Hz step rate)");
  const double steps = plant.delay_s / step_s;
  if (std::abs(steps - std::round(steps)) > 1e-6)
    throw InputError("plant.delay is " + numberText(plant.delay_s) + " s, expected a whole number of " +
                     numberText(step_s) + " s steps");
  if (plant.backlash > 0.0)
    for (int i = 0; i < model.legCount(); ++i)
      if (!(playCrossingSpeed(model, i) > 0.0))
        throw InputError("plant.backlash needs a speed limit for actuator " + std::to_string(i + 1) +
                         " (actuator_limits max_velocity, or the lift's motor_max_speed): the drive crosses the "
                         "play at that speed");
  if (plant.servo) {
    if (model.family != Family::Rss6)
      throw InputError("plant.servo: a hobby servo drives the cranks of a 6-RSS platform (family \"rss6\"), not a " +
                       std::string(familyName(model.family)) + " platform");
    validateHobbyServoParams(*plant.servo, "plant.servo");
    if (plant.dead_band > 0.0)
      throw InputError("plant.dead_band is " + numberText(plant.dead_band) +
                       ": with a hobby servo the servo's own dead band applies (plant.servo.dead_band_us)");
    if (plant.sensor.side != SensorSide::Joint)
      throw InputError(
          "plant.sensor.at is \"drive\": a hobby servo has no sensor at its motor that a controller could read; "
          "expected \"joint\" (an encoder on the crank)");
    if (!plant.sensor.exact() && !servo_outer_loop)
      throw InputError(
          "plant.sensor: a hobby servo closes its own loop on its potentiometer; without an outer loop "
          "(control.servo_loop) the controller measures nothing, so a sensor model would not be used");
  }
  if (plant.cylinder) {
    if (model.family != Family::Hexapod)
      throw InputError("plant.cylinder: an electric cylinder drives the legs of a hexapod, not a " +
                       std::string(familyName(model.family)) + " platform");
    validateElectricCylinderParams(*plant.cylinder, "plant.cylinder");
  }
  if (plant.viscous_friction > 0.0) {
    const Eigen::MatrixXd inertia = actuatorInertiaAtHome(plantModel(model, plant));
    for (int i = 0; i < model.legCount() && inertia.allFinite(); ++i)
      if (plant.viscous_friction * step_s > inertia(i, i))
        throw InputError("plant.friction.viscous is " + numberText(plant.viscous_friction) +
                         (rotary ? " N m s/rad" : " N s/m") + ": times the " + numberText(step_s) +
                         " s step it exceeds actuator " + std::to_string(i + 1) + "'s effective inertia " +
                         numberText(inertia(i, i)) + (rotary ? " kg m^2" : " kg") +
                         " at home, where the explicit friction term goes unstable; expected at most " +
                         numberText(inertia(i, i) / step_s) + " (or a shorter step)");
  }
}

std::string plantSummary(const Model& model, const Plant& plant) {
  if (plant.ideal()) return "ideal (the controller's model)";
  const bool rotary = model.isRotary();
  const char* position = rotary ? " rad" : " m";
  std::ostringstream s;
  const char* sep = "";
  auto item = [&](const std::string& text) {
    s << sep << text;
    sep = ", ";
  };
  if (plant.payload_mass)
    item("payload " + numberText(*plant.payload_mass) + " kg (model " + numberText(model.payload.mass) + " kg)");
  if (plant.payload_com) {
    const Vec3& c = *plant.payload_com;
    item("payload com [" + numberText(c.x()) + ", " + numberText(c.y()) + ", " + numberText(c.z()) + "] m");
  }
  if (plant.coulomb_friction > 0.0)
    item("Coulomb friction " + numberText(plant.coulomb_friction) + (rotary ? " N m" : " N"));
  if (plant.viscous_friction > 0.0)
    item("viscous friction " + numberText(plant.viscous_friction) + (rotary ? " N m s/rad" : " N s/m"));
  if (plant.backlash > 0.0) item("backlash " + numberText(plant.backlash) + position);
  if (plant.dead_band > 0.0) item("dead band " + numberText(plant.dead_band));
  if (plant.sensor.resolution > 0.0) item("sensor resolution " + numberText(plant.sensor.resolution) + position);
  if (plant.sensor.noise_rms > 0.0) item("sensor noise " + numberText(plant.sensor.noise_rms) + position + " RMS");
  if (plant.sensor.side == SensorSide::Drive) item("sensor at the drive");
  if (plant.delay_s > 0.0) item("delay " + numberText(1e3 * plant.delay_s) + " ms");
  if (plant.cylinder)
    item("electric cylinders (" + numberText(cylinderPeakForce(*plant.cylinder)) + " N peak, " +
         numberText(cylinderReflectedMass(*plant.cylinder)) + " kg reflected rotor and screw)");
  if (plant.servo)
    item("hobby servos (" + numberText(plant.servo->stall_torque_nm) + " N m stall, " +
         numberText(plant.servo->dead_band_us) + " us dead band, " + numberText(plant.servo->pwm_resolution_us) +
         " us PWM tick, " + numberText(1e3 * plant.servo->frame_period_s) + " ms frame)");
  return s.str();
}

}  // namespace stewart
