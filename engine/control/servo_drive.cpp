#include "engine/control/servo_drive.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "engine/core/error.hpp"

namespace stewart {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kKgfCmToNm = 9.80665e-2;  // 1 kgf cm = 9.80665 N x 0.01 m

std::string number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

[[noreturn]] void fail(std::string_view context, const char* field, double value, const std::string& expected) {
  throw InputError(std::string(context) + "/" + field + ": " + number(value) + ", expected " + expected);
}

void requireFinite(std::string_view context, const char* field, double value) {
  if (!std::isfinite(value)) fail(context, field, value, "a finite number");
}

void requirePositive(std::string_view context, const char* field, double value) {
  requireFinite(context, field, value);
  if (value <= 0.0) fail(context, field, value, "a value > 0");
}

void requireNonNegative(std::string_view context, const char* field, double value) {
  requireFinite(context, field, value);
  if (value < 0.0) fail(context, field, value, "a value >= 0");
}

double radPerMicrosecond(const HobbyServoParams& p) {
  return p.direction * p.travel_rad / (p.pulse_max_us - p.pulse_min_us);
}

// The pulse equivalent of an angle, without clamping (the pot reads any angle).
double rawPulseForAngle(const HobbyServoParams& p, double angle_rad) {
  return p.pulse_neutral_us + (angle_rad - p.neutral_angle_rad) / radPerMicrosecond(p);
}

double rawAngleForPulse(const HobbyServoParams& p, double pulse_us) {
  return p.neutral_angle_rad + (pulse_us - p.pulse_neutral_us) * radPerMicrosecond(p);
}

// Frames start within this fraction of a period of their nominal time, so
// times built as k dt land in the frame they name despite rounding.
constexpr double kFrameTolerance = 1e-9;
// A range end within this fraction of a tick of a tick counts as on it.
constexpr double kTickTolerance = 1e-9;

}  // namespace

HobbyServoParams mg995ServoParams() {
  HobbyServoParams p;
  // Datasheet (Tower Pro MG995): pulse width 1000-2000 us, pulse cycle 20 ms,
  // dead band width 5 us (older listings: 4 us), operating speed 0.20 s/60 deg
  // at 4.8 V (0.16 s at 6 V), no load.
  p.pulse_min_us = 1000.0;
  p.pulse_max_us = 2000.0;
  p.pulse_neutral_us = 1500.0;
  p.frame_period_s = 0.02;
  p.dead_band_us = 5.0;
  p.no_load_speed_rad_s = (kPi / 3.0) / 0.20;  // 5.236 rad/s
  // Paper 001 (the organ-motion platform): stall torque 13 kg-cm. The current
  // Tower Pro sheet gives 8.5 kgf cm at 4.8 V and 10 at 6 V; an older listing
  // 13 at 4.8 V and 15 at 6 V (with 0.17 s/60 deg). The paper's value is used.
  p.stall_torque_nm = 13.0 * kKgfCmToNm;  // 1.275 N m
  // Travel: the RC convention of about 0.09 deg/us, 90 deg over 1000-2000 us;
  // the datasheet's "180 deg" rotation is the same rate over 500-2500 us.
  p.travel_rad = kPi / 2.0;
  p.neutral_angle_rad = 0.0;
  p.direction = 1;
  // A PCA9685 at 50 Hz: 12-bit counter over the 20 ms frame, 4.883 us a tick.
  p.pwm_resolution_us = 20000.0 / 4096.0;
  // Engineering choices, not published: the motor's rotor (0.8 g cm^2, a
  // small iron-core can motor) and a 240:1 train (about 12,000 rpm at the
  // motor for 50 rpm out) give J N^2 = 4.6e-3 kg m^2 and a mechanical time
  // constant J N^2 omega_0 / T_stall = 19 ms, typical of such motors (10-30
  // ms). Full duty at 10 deg of error (111 us of pulse) makes the loop on
  // that inertia damped at zeta = 0.66.
  p.rotor_inertia_kgm2 = 8.0e-8;
  p.gear_ratio = 240.0;
  p.proportional_band_rad = 10.0 * kPi / 180.0;
  return p;
}

void validateHobbyServoParams(const HobbyServoParams& p, std::string_view context) {
  requirePositive(context, "pulse_min_us", p.pulse_min_us);
  requireFinite(context, "pulse_max_us", p.pulse_max_us);
  if (p.pulse_max_us <= p.pulse_min_us)
    fail(context, "pulse_max_us", p.pulse_max_us, "a value > pulse_min_us (" + number(p.pulse_min_us) + ")");
  const double span = p.pulse_max_us - p.pulse_min_us;
  requireFinite(context, "pulse_neutral_us", p.pulse_neutral_us);
  if (p.pulse_neutral_us <= p.pulse_min_us || p.pulse_neutral_us >= p.pulse_max_us)
    fail(context, "pulse_neutral_us", p.pulse_neutral_us,
         "a value strictly between pulse_min_us and pulse_max_us (" + number(p.pulse_min_us) + ", " +
             number(p.pulse_max_us) + ")");
  requirePositive(context, "travel_rad", p.travel_rad);
  requireFinite(context, "neutral_angle_rad", p.neutral_angle_rad);
  if (p.direction != 1 && p.direction != -1) fail(context, "direction", p.direction, "+1 or -1");
  requireNonNegative(context, "dead_band_us", p.dead_band_us);
  if (p.dead_band_us >= span)
    fail(context, "dead_band_us", p.dead_band_us, "a value below the pulse span (" + number(span) + " us)");
  requireNonNegative(context, "pwm_resolution_us", p.pwm_resolution_us);
  if (p.pwm_resolution_us >= span)
    fail(context, "pwm_resolution_us", p.pwm_resolution_us, "a value below the pulse span (" + number(span) + " us)");
  requirePositive(context, "frame_period_s", p.frame_period_s);
  requirePositive(context, "stall_torque_nm", p.stall_torque_nm);
  requirePositive(context, "no_load_speed_rad_s", p.no_load_speed_rad_s);
  requirePositive(context, "proportional_band_rad", p.proportional_band_rad);
  requirePositive(context, "gear_ratio", p.gear_ratio);
  requireNonNegative(context, "rotor_inertia_kgm2", p.rotor_inertia_kgm2);
}

ServoConversion pulseForAngle(const HobbyServoParams& p, double angle_rad) {
  const double raw = rawPulseForAngle(p, angle_rad);
  const double pulse = std::clamp(raw, p.pulse_min_us, p.pulse_max_us);
  return {pulse, pulse != raw};
}

ServoConversion angleForPulse(const HobbyServoParams& p, double pulse_us) {
  const double pulse = std::clamp(pulse_us, p.pulse_min_us, p.pulse_max_us);
  return {rawAngleForPulse(p, pulse), pulse != pulse_us};
}

double quantisePulse(const HobbyServoParams& p, double pulse_us) {
  const double clamped = std::clamp(pulse_us, p.pulse_min_us, p.pulse_max_us);
  const double res = p.pwm_resolution_us;
  if (res <= 0.0) return clamped;
  // The ticks that stay inside the range (validation keeps at least one).
  const double lowest = std::ceil(p.pulse_min_us / res - kTickTolerance);
  const double highest = std::floor(p.pulse_max_us / res + kTickTolerance);
  return std::clamp(std::round(clamped / res), lowest, highest) * res;
}

double hobbyServoReflectedInertia(const HobbyServoParams& p) {
  return p.rotor_inertia_kgm2 * p.gear_ratio * p.gear_ratio;
}

HobbyServoOutput hobbyServoStep(const HobbyServoParams& p, HobbyServoState& state, double t, double pulse_command_us,
                                double angle_rad, double rate_rad_s) {
  assert(std::isfinite(t) && std::isfinite(pulse_command_us) && std::isfinite(angle_rad) && std::isfinite(rate_rad_s));
  bool new_frame = false;
  if (!state.started) {
    state.started = true;
    state.frame_start_s = t;
    new_frame = true;
  } else {
    assert(t >= state.frame_start_s);
    const double frames = std::floor((t - state.frame_start_s) / p.frame_period_s + kFrameTolerance);
    if (frames >= 1.0) {
      state.frame_start_s += frames * p.frame_period_s;
      new_frame = true;
    }
  }
  if (new_frame) {
    state.held_pulse_us = quantisePulse(p, pulse_command_us);
    state.held_clamped = pulse_command_us < p.pulse_min_us || pulse_command_us > p.pulse_max_us;
  }

  HobbyServoOutput out;
  out.held_pulse_us = state.held_pulse_us;
  out.pulse_clamped = state.held_clamped;
  out.target_angle_rad = rawAngleForPulse(p, state.held_pulse_us);
  out.pulse_error_us = state.held_pulse_us - rawPulseForAngle(p, angle_rad);
  out.in_dead_band = std::abs(out.pulse_error_us) < p.dead_band_us;
  if (!out.in_dead_band) {
    const double raw_duty = (out.target_angle_rad - angle_rad) / p.proportional_band_rad;
    out.duty = std::clamp(raw_duty, -1.0, 1.0);
    out.saturated = out.duty != raw_duty;
  }
  // Torque-speed line at the output; with zero duty the bridge brakes.
  const double raw_torque = p.stall_torque_nm * (out.duty - rate_rad_s / p.no_load_speed_rad_s);
  out.torque_nm = std::clamp(raw_torque, -p.stall_torque_nm, p.stall_torque_nm);
  out.saturated = out.saturated || out.torque_nm != raw_torque;
  return out;
}

ElectricCylinderParams rexrothEmc100Params() {
  ElectricCylinderParams p;
  // Bosch Rexroth, Electromechanical Cylinders EMC, R310A 3306 (02.2012),
  // "Technical Data and Dimensions EMC", size 100, ball screw 40 x 20:
  // dynamic load rating 29,000 N, maximum load Fmax 29,000 N, maximum drive
  // torque Mp 102.57 N m, maximum linear speed 0.73 m/s (less for long
  // strokes, catalogue chart), maximum travel 1500 mm.
  p.lead_m = 0.020;
  // Implied by that row: Fmax = eta 2 pi Mp / P gives eta = 0.900.
  p.efficiency = 0.90;
  // Derived, not published: the friction-angle model of a screw, eta =
  // tan(lambda) / tan(lambda + phi), with the lead angle tan(lambda) =
  // P / (pi d0) = 0.159 and eta = 0.90 gives phi = 0.98 deg; back-driven,
  // eta' = tan(lambda - phi) / tan(lambda) = 0.89.
  p.backdrive_efficiency = 0.89;
  p.max_motor_speed_rad_s = 2.0 * kPi * 0.73 / p.lead_m;  // 229 rad/s (2190 rpm) at 0.73 m/s
  // Solid steel screw of the nominal diameter d0 = 40 mm over 0.95 m (the 0.7
  // m stroke, nut and bearings): pi rho d^4 l / 32 with rho = 7850 kg/m^3.
  p.screw_inertia_kgm2 = kPi * 7850.0 * std::pow(0.040, 4) * 0.95 / 32.0;  // 1.87e-3 kg m^2
  // Chosen, not from a datasheet: an AC servo motor of the size the EMC-100
  // is offered with, peak torque k_t i_max = 100.8 N m (just under Mp, so a
  // 28.5 kN peak force), rotor with brake and coupling 50 kg cm^2.
  p.torque_constant_nm_per_a = 2.1;
  p.max_current_a = 48.0;
  p.rotor_inertia_kgm2 = 50.0e-4;
  // Chosen: the drive cuts motoring current over the last 5 % of speed.
  p.speed_limit_band_rad_s = 0.05 * p.max_motor_speed_rad_s;
  return p;
}

void validateElectricCylinderParams(const ElectricCylinderParams& p, std::string_view context) {
  requirePositive(context, "torque_constant_nm_per_a", p.torque_constant_nm_per_a);
  requirePositive(context, "max_current_a", p.max_current_a);
  requirePositive(context, "lead_m", p.lead_m);
  requirePositive(context, "efficiency", p.efficiency);
  if (p.efficiency > 1.0) fail(context, "efficiency", p.efficiency, "a value in (0, 1]");
  requirePositive(context, "backdrive_efficiency", p.backdrive_efficiency);
  if (p.backdrive_efficiency > 1.0) fail(context, "backdrive_efficiency", p.backdrive_efficiency, "a value in (0, 1]");
  requireNonNegative(context, "rotor_inertia_kgm2", p.rotor_inertia_kgm2);
  requireNonNegative(context, "screw_inertia_kgm2", p.screw_inertia_kgm2);
  requirePositive(context, "max_motor_speed_rad_s", p.max_motor_speed_rad_s);
  requireNonNegative(context, "speed_limit_band_rad_s", p.speed_limit_band_rad_s);
  if (p.speed_limit_band_rad_s > p.max_motor_speed_rad_s)
    fail(context, "speed_limit_band_rad_s", p.speed_limit_band_rad_s,
         "a value <= max_motor_speed_rad_s (" + number(p.max_motor_speed_rad_s) + ")");
}

double cylinderReflectedMass(const ElectricCylinderParams& p) {
  const double radians_per_metre = 2.0 * kPi / p.lead_m;
  return (p.rotor_inertia_kgm2 + p.screw_inertia_kgm2) * radians_per_metre * radians_per_metre;
}

double cylinderPeakForce(const ElectricCylinderParams& p) {
  return p.efficiency * 2.0 * kPi * p.torque_constant_nm_per_a * p.max_current_a / p.lead_m;
}

double cylinderMaxLegSpeed(const ElectricCylinderParams& p) {
  return p.lead_m * p.max_motor_speed_rad_s / (2.0 * kPi);
}

CylinderOutput electricCylinderForce(const ElectricCylinderParams& p, double current_command_a, double leg_rate_m_s) {
  assert(std::isfinite(current_command_a) && std::isfinite(leg_rate_m_s));
  CylinderOutput out;
  out.motor_speed_rad_s = 2.0 * kPi * leg_rate_m_s / p.lead_m;
  double current = std::clamp(current_command_a, -p.max_current_a, p.max_current_a);
  out.saturated = current != current_command_a;
  if (current * out.motor_speed_rad_s > 0.0) {
    // Motoring: the speed limitation lowers the current limit towards zero.
    const double speed = std::abs(out.motor_speed_rad_s);
    const double margin = p.max_motor_speed_rad_s - speed;
    double fraction = margin > 0.0 ? 1.0 : 0.0;
    if (p.speed_limit_band_rad_s > 0.0) fraction = std::clamp(margin / p.speed_limit_band_rad_s, 0.0, 1.0);
    const double limit = fraction * p.max_current_a;
    if (std::abs(current) > limit) {
      current = std::copysign(limit, current);
      out.speed_limited = true;
      out.saturated = true;
    }
  }
  out.current_a = current;
  out.motor_torque_nm = p.torque_constant_nm_per_a * current;
  out.back_driven = out.motor_torque_nm * out.motor_speed_rad_s < 0.0;
  const double ideal_force = 2.0 * kPi * out.motor_torque_nm / p.lead_m;
  out.force_n = out.back_driven ? ideal_force / p.backdrive_efficiency : p.efficiency * ideal_force;
  return out;
}

CylinderDuty cylinderDuty(const ElectricCylinderParams& p, std::span<const double> time,
                          std::span<const double> leg_rate, std::span<const double> leg_acceleration,
                          std::span<const double> force) {
  const std::size_t n = time.size();
  if (n < 2 || leg_rate.size() != n || leg_acceleration.size() != n || force.size() != n)
    throw InputError("cylinder duty: " + std::to_string(n) + " times, " + std::to_string(leg_rate.size()) + " rates, " +
                     std::to_string(leg_acceleration.size()) + " accelerations and " + std::to_string(force.size()) +
                     " forces; expected as many of each, at least 2");
  const double radians_per_metre = 2.0 * kPi / p.lead_m;
  const double inertia = p.rotor_inertia_kgm2 + p.screw_inertia_kgm2;
  CylinderDuty d;
  d.time.assign(time.begin(), time.end());
  d.speed.resize(n);
  d.torque.resize(n);
  std::vector<double>& torque = d.torque;
  for (std::size_t k = 0; k < n; ++k) {
    const double f = force[k], rate = leg_rate[k];
    const double through_screw =
        f * rate >= 0.0 ? f / (radians_per_metre * p.efficiency) : f * p.backdrive_efficiency / radians_per_metre;
    torque[k] = inertia * radians_per_metre * leg_acceleration[k] + through_screw;
    d.speed[k] = radians_per_metre * rate;
    const double speed = std::abs(d.speed[k]);
    d.peak_speed = std::max(d.peak_speed, speed);
    if (std::abs(torque[k]) > d.peak_torque) {
      d.peak_torque = std::abs(torque[k]);
      d.peak_torque_time = time[k];
      d.peak_torque_speed = speed;
    }
  }
  double integral = 0.0;
  for (std::size_t k = 1; k < n; ++k)
    integral += 0.5 * (torque[k - 1] * torque[k - 1] + torque[k] * torque[k]) * (time[k] - time[k - 1]);
  const double duration = time[n - 1] - time[0];
  d.rms_torque = duration > 0.0 ? std::sqrt(integral / duration) : d.peak_torque;
  d.torque_margin = 1.0 - d.peak_torque / (p.torque_constant_nm_per_a * p.max_current_a);
  d.speed_margin = 1.0 - d.peak_speed / p.max_motor_speed_rad_s;
  return d;
}

}  // namespace stewart
