#include "engine/control/pid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace stewart {
namespace {

// First-order low-pass step towards `raw` (exact discretisation of
// tau y' = raw - y over dt, so it is stable for any dt).
double lowPass(double filtered, double raw, double cutoff_hz, double dt) {
  if (cutoff_hz <= 0.0) return raw;
  const double tau = 1.0 / (2.0 * std::numbers::pi * cutoff_hz);
  const double alpha = 1.0 - std::exp(-dt / tau);
  return filtered + alpha * (raw - filtered);
}

// The shared part: integral, output, clamping and anti-windup, with the
// derivative state already updated.
PidOutput pidFinish(const PidGains& gains, PidState& state, double error, double dt, double feedforward, double min,
                    double max) {
  const double integral_before = state.integral;
  state.integral += error * dt;
  const double without_integral = feedforward + gains.kp * error + gains.kd * state.filtered_derivative;
  PidOutput out;
  out.unsaturated = without_integral + gains.ki * state.integral;
  out.output = std::clamp(out.unsaturated, min, max);
  out.saturated = out.output != out.unsaturated;
  if (out.saturated && gains.ki != 0.0) {
    // Conditional integration: no integration that pushes further into the limit.
    const bool deeper =
        (out.unsaturated > max && gains.ki * error > 0.0) || (out.unsaturated < min && gains.ki * error < 0.0);
    if (deeper) state.integral = integral_before;
    // Back-calculation: while the integral term pushes into the limit, drive
    // it towards the value that just meets the limit, at rate gain, but not
    // past zero: it unwinds the integral and never turns it into a bias that
    // cancels an excess of P and D (which would then hold a position error
    // long after the saturation). The factor is capped at 1 so a large
    // gain x dt lands on the target instead of overshooting it.
    const double excess_sign = out.unsaturated > max ? 1.0 : -1.0;
    if (gains.ki * state.integral * excess_sign > 0.0) {
      const double factor = std::min(gains.back_calculation_gain * dt, 1.0);
      const double at_limit = (out.output - without_integral) / gains.ki;
      const double target = state.integral > 0.0 ? std::max(at_limit, 0.0) : std::min(at_limit, 0.0);
      state.integral += factor * (target - state.integral);
    }
  }
  state.previous_error = error;
  state.started = true;
  return out;
}

}  // namespace

PidOutput pidUpdate(const PidGains& gains, PidState& state, double error, double dt, double feedforward, double min,
                    double max) {
  assert(dt > 0.0 && min <= max);
  if (state.started) {
    const double raw = (error - state.previous_error) / dt;
    state.filtered_derivative = lowPass(state.filtered_derivative, raw, gains.derivative_cutoff_hz, dt);
  } else {
    state.filtered_derivative = 0.0;  // no derivative kick from the initial error
  }
  return pidFinish(gains, state, error, dt, feedforward, min, max);
}

PidOutput pidUpdateWithRate(const PidGains& gains, PidState& state, double error, double error_rate, double dt,
                            double feedforward, double min, double max) {
  assert(dt > 0.0 && min <= max);
  state.filtered_derivative =
      state.started ? lowPass(state.filtered_derivative, error_rate, gains.derivative_cutoff_hz, dt) : error_rate;
  return pidFinish(gains, state, error, dt, feedforward, min, max);
}

namespace {
// The low-pass's weight of a new sample (1 without a filter, and on the
// first update, where the filter starts at its input).
double filterWeight(const PidGains& gains, const PidState& state, double dt) {
  if (!state.started || gains.derivative_cutoff_hz <= 0.0) return 1.0;
  const double tau = 1.0 / (2.0 * std::numbers::pi * gains.derivative_cutoff_hz);
  return 1.0 - std::exp(-dt / tau);
}
}  // namespace

StablePdTerms stablePdTerms(const PidGains& gains, const PidState& state, double error, double step_rate_error,
                            double dt) {
  assert(dt > 0.0);
  const double alpha = filterWeight(gains, state, dt);
  const double derivative = state.filtered_derivative + alpha * (step_rate_error - state.filtered_derivative);
  StablePdTerms t;
  t.base = gains.kp * (error + dt * step_rate_error) + gains.ki * (state.integral + error * dt) + gains.kd * derivative;
  // The step's own acceleration moves the end-of-step rate by dt qdd and,
  // through the semi-implicit integrator (q+ = q + dt qd+), the position by
  // dt^2 qdd.
  t.acceleration_gain = (gains.kp * dt + gains.kd * alpha) * dt;
  return t;
}

void stablePdCommit(const PidGains& gains, PidState& state, double error, double step_rate_error,
                    double predicted_acceleration, double dt, bool hold_integral) {
  const double alpha = filterWeight(gains, state, dt);
  const double raw = step_rate_error - dt * predicted_acceleration;  // the rate error at the end of the step
  state.filtered_derivative += alpha * (raw - state.filtered_derivative);
  if (!hold_integral) state.integral += error * dt;
  state.previous_error = error;
  state.started = true;
}

}  // namespace stewart
