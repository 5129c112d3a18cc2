#pragma once
// The plant: how the simulated machine differs from the model its controller
// believes (the project's platform). The feed-forward, the stable PD's
// dynamics solve and the default gains use the project's model; Bullet
// simulates the plant. An ideal plant (all defaults) is the model itself.
//
// Per actuator, in the order the signals pass (units: m, N for prismatic
// actuators; rad, N m for rotary ones; controller-side commands, motor N m
// for the lift, in the dead band):
//   measurement  the joint position, or the drive side of the transmission's
//                play (sensor at the drive: a motor encoder), quantised to
//                `resolution` and with white Gaussian noise of `noise_rms`;
//                with either set, the rate is the backward difference of the
//                measured positions through a first-order low-pass at
//                `velocity_filter_hz` (as a drive estimates speed from an
//                encoder), else the joint's rate.
//   delay        the command reaches the drive `delay_s` later (a whole
//                number of steps: bus, sample-and-hold and computation).
//   dead band    a command within +-dead_band delivers nothing; beyond it the
//                command less the dead band (a continuous dead zone).
//   play         the transmission has a total play `backlash`; the drive
//                side is massless and crosses the play at the actuator's
//                speed limit, delivering nothing until it bears on the other
//                flank (so every reversal of the effort costs backlash /
//                speed seconds without effort).
//   friction     at the actuator joint: Coulomb (bounded by `coulomb`; the
//                joint sticks while the rest of the efforts on it, through
//                the plant's dynamics, stay below it: a box-constrained
//                complementarity problem solved each step, closed_loop.cpp)
//                plus viscous (-viscous x rate, explicit, so viscous x step
//                must stay below the actuator's inertia).
// The payload the plant carries can differ from the model's in mass (its
// inertia scaled with the mass) and centre of mass (platform frame).
//
// A hobby servo as the drive (6-RSS only; engine/control/servo_drive.hpp):
// the machine is then the hardware paper 001 built, not its Simscape model.
// The controller sends each servo the pulse for its commanded crank angle
// (centred on the crank's home angle) and the servo closes its own loop on
// its potentiometer: PWM quantisation, the 20 ms frame, the dead band, the
// proportional band and the motor's torque-speed line; its rotor's reflected
// inertia J N^2 is added to each crank. The workbench's PID, the
// feed-forward and the dead band above play no part; the sensor only serves
// the controller's optional outer loop (paper 001's cascaded scheme,
// ControllerSettings::servo_loop), whose output is the servo's setpoint.
//
// An electric cylinder as the drive (hexapod only): the controller's force
// command becomes the motor current i = F L / (2 pi eta k_t) of a drive in
// torque mode, and the cylinder delivers what its current limit, speed limit
// and (back-driven) efficiency allow; its rotor and screw, J (2 pi / L)^2
// (about 680 kg for the EMC-100), move with each leg: each step the legs'
// accelerations are solved from the plant's joint-space dynamics with that
// mass added, and Bullet receives the drive force less the mass times them.

#include <cstdint>
#include <optional>
#include <string>

#include "engine/control/servo_drive.hpp"
#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"

namespace stewart {

enum class SensorSide { Joint, Drive };
const char* sensorSideName(SensorSide side);  // "joint", "drive"

struct PlantSensor {
  SensorSide side = SensorSide::Joint;
  double resolution = 0.0;            // m or rad; 0 = exact
  double noise_rms = 0.0;             // m or rad
  double velocity_filter_hz = 100.0;  // low-pass of the differenced position (used with resolution or noise)
  bool exact() const { return resolution == 0.0 && noise_rms == 0.0; }
};

struct Plant {
  std::optional<double> payload_mass;  // kg; unset = the model's
  std::optional<Vec3> payload_com;     // m, platform frame; unset = the model's
  double coulomb_friction = 0.0;       // N or N m at each actuator joint
  double viscous_friction = 0.0;       // N s/m or N m s/rad
  double backlash = 0.0;               // m or rad, total play of each transmission
  double dead_band = 0.0;              // controller-side command units
  PlantSensor sensor;
  double delay_s = 0.0;
  std::optional<HobbyServoParams> servo;           // the drive of every crank (neutral angle: the crank's home angle)
  std::optional<ElectricCylinderParams> cylinder;  // the drive of every leg (hexapod)
  std::uint64_t seed = 1;                          // of the sensor noise
  std::string note;                                // where the values come from

  bool ideal() const;
};

// The model Bullet simulates: the controller's model with the plant's payload.
Model plantModel(const Model& model, const Plant& plant);

// Throws InputError naming the field ("plant.friction.viscous", ...), its
// value and what was expected: negative or non-finite values, a delay that is
// not a whole number of steps, a velocity filter above the Nyquist rate, a
// backlash on an actuator without a speed limit, a viscous friction whose
// explicit term would go unstable at this step, a sensor on hobby servos
// without an outer loop of the controller's (`servo_outer_loop`) to use it.
void validatePlant(const Model& model, const Plant& plant, double step_s, bool servo_outer_loop = false);

// One line for reports, e.g. "payload 1.2 kg, Coulomb 0.02 N m, ..."; "ideal"
// for an ideal plant.
std::string plantSummary(const Model& model, const Plant& plant);

// The speed [m/s or rad/s at the joint] at which the drive side crosses the
// play: the actuator's max_velocity, or the lift motor's speed limit over the
// gear ratio; 0 if the model has none.
double playCrossingSpeed(const Model& model, int actuator);

}  // namespace stewart
