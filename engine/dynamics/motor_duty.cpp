#include "engine/dynamics/motor_duty.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/core/error.hpp"

namespace stewart {
namespace {

constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;  // rad/s per rpm
// An axis slower than this throughout is held (rad/s; 1e-3 deg/s).
constexpr double kStill = 1e-3 * std::numbers::pi / 180.0;

std::string text(const char* format, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c, d);
  return buf;
}

// Motor torque of one sample (the header's formula).
double motorTorque(const SerialAxis& axis, double w, double alpha, double tau_axis) {
  const double n = axis.gear_ratio, j = axis.motor_inertia + axis.gear_inertia;
  const double tau_load = tau_axis - n * n * j * alpha;
  const bool back_driven = tau_load * w < 0.0;
  return j * n * alpha +
         (back_driven ? tau_load * axis.gear_efficiency_back_driven / n : tau_load / (n * axis.gear_efficiency));
}

// Trapezoidal integral of f over the samples.
template <class F>
double integral(std::span<const double> t, const F& f) {
  double sum = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) sum += 0.5 * (f(k - 1) + f(k)) * (t[k] - t[k - 1]);
  return sum;
}

void rate(const MotorData& motor, MotorDuty& d) {
  d.rated = true;
  d.motor = motor.name;
  d.intermittent_margin = std::numeric_limits<double>::infinity();
  std::size_t worst = 0;  // the sample of the smallest intermittent margin
  for (std::size_t k = 0; k < d.time.size(); ++k) {
    const double available = curveTorque(motor.intermittent, std::abs(d.speed[k]));
    const double margin = available > 0.0 ? 1.0 - std::abs(d.torque[k]) / available : -INFINITY;
    if (margin < d.intermittent_margin) {
      d.intermittent_margin = margin;
      d.intermittent_time = d.time[k];
      worst = k;
    }
  }
  const double continuous = curveTorque(motor.continuous, d.mean_speed);
  d.continuous_margin = continuous > 0.0 ? 1.0 - d.rms_torque / continuous : -INFINITY;
  d.speed_margin = 1.0 - d.peak_speed / motor.max_speed;
  if (d.held && motor.brake_torque > 0.0) d.brake_margin = 1.0 - d.peak_torque / motor.brake_torque;

  std::string failure;
  const bool on_brake = d.held && motor.brake_torque > 0.0;  // the brake holds, the motor is off
  if (on_brake) {
    if (d.brake_margin < 0.0)
      failure = text("holding %.4g N m above the brake's %.4g N m", d.peak_torque, motor.brake_torque);
  } else if (d.intermittent_margin < 0.0) {
    const std::size_t k = worst;
    failure = text("%.4g N m at %.4g rpm (t = %.4g s) above the intermittent curve's %.4g N m", std::abs(d.torque[k]),
                   std::abs(d.speed[k]) / kRpm, d.time[k], curveTorque(motor.intermittent, std::abs(d.speed[k])));
  } else if (d.continuous_margin < 0.0) {
    failure = text("RMS %.4g N m at a mean %.4g rpm above the continuous curve's %.4g N m", d.rms_torque,
                   d.mean_speed / kRpm, curveTorque(motor.continuous, d.mean_speed));
  } else if (d.speed_margin < 0.0) {
    failure = text("peak speed %.4g rpm above the maximum %.4g rpm", d.peak_speed / kRpm, motor.max_speed / kRpm);
  }
  d.pass = failure.empty();
  if (on_brake && d.pass) {
    d.verdict = text("pass: holding %.4g N m (margin %.0f %% to the brake)", d.peak_torque, 100.0 * d.brake_margin);
    return;
  }
  d.verdict = d.pass ? text(
                           "pass: peak %.4g N m (margin %.0f %% to the intermittent curve), RMS %.4g N m (margin "
                           "%.0f %% to the continuous curve)",
                           d.peak_torque, 100.0 * d.intermittent_margin, d.rms_torque, 100.0 * d.continuous_margin)
                     : "fail: " + failure;
  if (d.pass && d.held) d.verdict += ", held by the motor (no brake given)";
}

}  // namespace

double curveTorque(const std::vector<MotorCurvePoint>& curve, double speed) {
  speed = std::abs(speed);
  for (std::size_t k = 1; k < curve.size(); ++k) {
    if (speed > curve[k].speed) continue;
    const double f = (speed - curve[k - 1].speed) / (curve[k].speed - curve[k - 1].speed);
    return curve[k - 1].torque + f * (curve[k].torque - curve[k - 1].torque);
  }
  return 0.0;
}

MotorDuty motorDuty(const SerialAxis& axis, std::span<const double> time, std::span<const double> velocity,
                    std::span<const double> acceleration, std::span<const double> axis_torque) {
  const std::size_t n = time.size();
  if (n < 2 || velocity.size() != n || acceleration.size() != n || axis_torque.size() != n)
    throw InputError("motor duty of " + axis.name + ": " + std::to_string(n) + " times, " +
                     std::to_string(velocity.size()) + " velocities, " + std::to_string(acceleration.size()) +
                     " accelerations and " + std::to_string(axis_torque.size()) +
                     " torques, expected equal counts of at least 2");
  MotorDuty d;
  d.time.assign(time.begin(), time.end());
  d.held = true;
  for (std::size_t k = 0; k < n; ++k) {
    d.speed.push_back(axis.gear_ratio * velocity[k]);
    d.torque.push_back(motorTorque(axis, velocity[k], acceleration[k], axis_torque[k]));
    d.held = d.held && std::abs(velocity[k]) < kStill;
    if (std::abs(d.torque[k]) > d.peak_torque) {
      d.peak_torque = std::abs(d.torque[k]);
      d.peak_torque_time = time[k];
      d.peak_torque_speed = d.speed[k];
    }
    d.peak_speed = std::max(d.peak_speed, std::abs(d.speed[k]));
  }
  const double duration = time.back() - time.front();
  d.rms_torque = std::sqrt(integral(time, [&](std::size_t k) { return d.torque[k] * d.torque[k]; }) / duration);
  d.mean_speed = integral(time, [&](std::size_t k) { return std::abs(d.speed[k]); }) / duration;
  if (axis.motor) rate(*axis.motor, d);
  return d;
}

}  // namespace stewart
