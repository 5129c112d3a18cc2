#pragma once
// Drive models that sit between a controller and the mechanism as plants:
// what a real drive delivers for its command, given the shaft's state.
//
// Hobby servo (the 6-RSS organ-motion platform, MG-995 class). The command is
// a pulse width, repeated every frame (20 ms). The servo closes its own
// position loop: a potentiometer on the output shaft, a proportional
// controller, an H-bridge (duty in [-1, 1]), a DC motor and a gear train.
//   pulse:  clamped to [pulse_min, pulse_max] (as a servo controller library
//           does), rounded to the PWM generator's tick, sampled at the frame
//           boundaries and held over the frame (zero-order hold).
//   target: angle(pulse) = neutral_angle + direction (pulse - pulse_neutral) travel / (pulse_max - pulse_min)
//   error:  e_p = held pulse - the pulse equivalent of the pot angle (us),
//           e = target - angle (rad).
//   dead band: no drive while |e_p| < dead_band_us (the analog servo IC
//           ignores error pulses shorter than its dead band; so a command
//           change smaller than the dead band does not move a servo sitting
//           on its target, and the servo stops driving once it is within the
//           dead band of its target).
//   duty:   0 in the dead band, else clamp(e / proportional_band, -1, 1).
//   torque: T = T_stall (duty - omega / omega_0), clamped to +-T_stall: the
//           averaged torque-speed line of a PWM-driven DC motor, reflected
//           to the output shaft. At zero duty the bridge brakes (both motor
//           terminals tied together): T = -T_stall omega / omega_0. Chosen
//           over coasting (T = 0) because a slow-decay PWM bridge, as in
//           servo ICs, shorts the motor in its off phases, so the same line
//           holds for every duty, zero included, and a servo resting in its
//           dead band is damped rather than free.
// The internal drive is modelled as continuous in time (the bridge's PWM and
// the motor's electrical time constant are far faster than the mechanics);
// an analog servo's once-per-frame drive bursts are averaged. Not modelled:
// gear backlash and friction (T_stall and omega_0 are measured at the output,
// so they include the gear losses at those two points), supply sag, end stops
// (the mechanism's), the behaviour without pulses.
//
// Electric cylinder (the hexapod's legs): a servo motor under current control
// turning a ball screw of lead L. Signs: positive current gives positive motor
// torque, which extends the leg; the force F acts on the leg along its
// extension, and the leg rate v is positive when extending. omega = 2 pi v / L.
//   driving (T omega > 0, and at standstill):  F = eta 2 pi T / L
//   back-driven (T omega < 0, the leg does work on the screw and the motor
//   brakes): F = 2 pi T / (eta_back L); the screw's losses then help the
//   motor, so the same torque holds more force.
// Current limited to +-max_current; at the motor's speed limit the current in
// the direction of motion (motoring) falls linearly to zero over the last
// speed_limit_band of speed (a drive's speed limitation in torque mode);
// braking current is never cut. The rotor and screw inertia is not in the
// force: the caller adds the reflected mass J (2 pi / L)^2 to the leg.

#include <span>
#include <string_view>
#include <vector>

namespace stewart {

struct HobbyServoParams {
  double pulse_min_us = 1000.0;
  double pulse_max_us = 2000.0;
  // The pulse at the caller's zero angle. A real servo need: brands differ
  // (1500 us for JR and Tower Pro, 1520 us for Futaba).
  double pulse_neutral_us = 1500.0;
  double travel_rad = 0.0;         // output rotation over pulse_min..pulse_max
  double neutral_angle_rad = 0.0;  // output angle at pulse_neutral_us (the caller's zero offset)
  // +1: the angle grows with the pulse, -1: it falls. A real servo need: the
  // mirrored servos of a 6-RSS platform turn the other way for the same pulse.
  int direction = 1;
  double dead_band_us = 0.0;       // no drive while |pulse error| < dead_band_us
  double pwm_resolution_us = 0.0;  // tick of the pulse generator (0 = exact pulses)
  double frame_period_s = 0.02;
  double stall_torque_nm = 0.0;        // at the output shaft
  double no_load_speed_rad_s = 0.0;    // at the output shaft, full duty
  double proportional_band_rad = 0.0;  // position error that gives full duty
  double gear_ratio = 1.0;             // motor turns per output turn
  double rotor_inertia_kgm2 = 0.0;     // motor rotor; J N^2 at the output
};

// Tower Pro MG-995 at 4.8 V with a PCA9685 pulse generator at 50 Hz: the
// parameter set and the sources are in the definition. The datasheet's 0.2 s
// per 60 deg is taken as the no-load speed, so a 60 deg step on the bare
// servo takes 0.229 s: 19 ms of acceleration lag and the proportional band's
// slower approach come on top.
HobbyServoParams mg995ServoParams();

// Throws InputError naming `context` + "/" + the field, its value and what was
// expected, for parameters that are not physical (e.g. pulse_max_us <=
// pulse_min_us, a non-positive stall torque, a negative dead band).
void validateHobbyServoParams(const HobbyServoParams& params, std::string_view context);

// A conversion whose input was outside the pulse range and was clamped to it.
struct ServoConversion {
  double value = 0.0;
  bool clamped = false;
};

// The pulse (us) that commands `angle_rad`, clamped to [pulse_min, pulse_max]
// (flagged); not quantised.
ServoConversion pulseForAngle(const HobbyServoParams& params, double angle_rad);
// The angle (rad) a pulse commands; a pulse outside the range is clamped to it
// first (flagged), as a servo controller library would before sending it.
ServoConversion angleForPulse(const HobbyServoParams& params, double pulse_us);
// The pulse the generator emits: the nearest multiple of pwm_resolution_us
// within [pulse_min, pulse_max] (the pulse itself if the resolution is 0).
double quantisePulse(const HobbyServoParams& params, double pulse_us);
// J N^2: the rotor's inertia seen at the output shaft (kg m^2).
double hobbyServoReflectedInertia(const HobbyServoParams& params);

// What the servo's electronics remember: the pulse of the current frame.
struct HobbyServoState {
  bool started = false;
  double frame_start_s = 0.0;  // start of the frame whose pulse is held
  double held_pulse_us = 0.0;  // clamped and quantised
  bool held_clamped = false;   // the held pulse's command was outside the range
};

struct HobbyServoOutput {
  double torque_nm = 0.0;  // on the output shaft, in the direction of growing angle
  double duty = 0.0;       // H-bridge duty in [-1, 1]
  double held_pulse_us = 0.0;
  double target_angle_rad = 0.0;  // the angle the held pulse commands
  double pulse_error_us = 0.0;    // held pulse - pulse equivalent of the shaft angle
  bool in_dead_band = false;      // no drive: |pulse_error_us| < dead_band_us
  bool saturated = false;         // duty at +-1 or torque clipped to +-stall
  bool pulse_clamped = false;     // the held pulse's command was outside the range
};

// One step of the servo at time t (s, non-decreasing over calls): samples
// `pulse_command_us` if t starts a new frame (the first call starts the first
// frame), then gives the shaft torque for the shaft's angle and rate.
HobbyServoOutput hobbyServoStep(const HobbyServoParams& params, HobbyServoState& state, double t,
                                double pulse_command_us, double angle_rad, double rate_rad_s);

struct ElectricCylinderParams {
  double torque_constant_nm_per_a = 0.0;
  double max_current_a = 0.0;
  double lead_m = 0.0;                // screw travel per revolution
  double efficiency = 0.9;            // motor drives the leg
  double backdrive_efficiency = 0.9;  // the leg drives the motor
  double rotor_inertia_kgm2 = 0.0;    // motor rotor (with brake, coupling)
  double screw_inertia_kgm2 = 0.0;    // screw shaft
  double max_motor_speed_rad_s = 0.0;
  double speed_limit_band_rad_s = 0.0;  // motoring current falls to 0 over this band below the limit (0 = hard cut)
};

// Bosch Rexroth EMC-100 cylinder with a 40 x 20 ball screw and a servo motor
// of its size class, for a 0.7 m stroke: values and sources in the definition.
ElectricCylinderParams rexrothEmc100Params();

// Throws InputError naming `context` + "/" + the field, its value and what was
// expected (e.g. a non-positive lead, an efficiency outside (0, 1]).
void validateElectricCylinderParams(const ElectricCylinderParams& params, std::string_view context);

// (J_rotor + J_screw) (2 pi / L)^2: the rotating parts' inertia seen at the leg (kg).
double cylinderReflectedMass(const ElectricCylinderParams& params);
// eta 2 pi k_t i_max / L: the largest force the motor can drive (N).
double cylinderPeakForce(const ElectricCylinderParams& params);
// L omega_max / (2 pi): the leg speed at the motor's speed limit (m/s).
double cylinderMaxLegSpeed(const ElectricCylinderParams& params);

struct CylinderOutput {
  double force_n = 0.0;  // on the leg, positive extends it
  double motor_torque_nm = 0.0;
  double motor_speed_rad_s = 0.0;
  double current_a = 0.0;  // after the current and speed limits
  bool saturated = false;  // a limit cut the current
  bool speed_limited = false;
  bool back_driven = false;  // T omega < 0: force through backdrive_efficiency
};

// The force the cylinder applies for a current command at leg rate
// `leg_rate_m_s` (no reflected inertia; see cylinderReflectedMass).
CylinderOutput electricCylinderForce(const ElectricCylinderParams& params, double current_command_a,
                                     double leg_rate_m_s);

// What the cylinder's motor must deliver for a leg motion (sizing, as
// motorDuty does for a serial axis): at each sample the motor speed
// omega = 2 pi q' / L and torque
//   tau = J 2 pi q'' / L + f L / (2 pi eta)    driving (f q' >= 0)
//   tau = J 2 pi q'' / L + f L eta_b / (2 pi)  back-driven (f q' < 0)
// with J the rotor and screw inertia and f the force the leg's actuator
// exerts (the inverse dynamics' actuator effort, the rotating parts not in
// it). Checked against the drive's peak torque k_t i_max and its speed limit;
// the margins are 1 - needed / available (negative: exceeded).
struct CylinderDuty {
  double peak_torque = 0.0;                 // max |tau|, N m
  double peak_torque_time = 0.0;            // s
  double peak_torque_speed = 0.0;           // rad/s there
  double rms_torque = 0.0;                  // sqrt(integral tau^2 dt / T)
  double peak_speed = 0.0;                  // max |omega|, rad/s
  double torque_margin = 0.0;               // 1 - peak torque / (k_t i_max)
  double speed_margin = 0.0;                // 1 - peak speed / max_motor_speed
  std::vector<double> time, speed, torque;  // s, rad/s, N m per sample (signed)
};
// time increasing, at least 2 samples, all spans the same size; throws
// InputError otherwise.
CylinderDuty cylinderDuty(const ElectricCylinderParams& params, std::span<const double> time,
                          std::span<const double> leg_rate, std::span<const double> leg_acceleration,
                          std::span<const double> force);

}  // namespace stewart
