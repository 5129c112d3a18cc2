#pragma once
// Per-actuator PID control. Gains are data, the controller's memory (integral,
// filtered derivative, previous measurement) is state the caller owns, so a
// simulation can be copied, reset or stepped from outside (MuJoCo's model/data
// split).
//
//   u = ff + Kp e + Ki integral(e) + Kd d/dt(e) (filtered),  e = command - measured
// The derivative acts on the error through a first-order low-pass of time
// constant 1 / (2 pi derivative_cutoff_hz) (no filter if 0). Anti-windup by
// conditional integration with back-calculation: while the output saturates
// the integral is driven back at rate (u_sat - u) / Ki * back_calculation_gain,
// as long as it pushes into the limit and not past zero (it unwinds; it is
// never wound the other way to cancel an excess of P and D).

#include <string>
#include <vector>

namespace stewart {

struct PidGains {
  double kp = 0.0;                     // effort per unit error (N/m or N m/rad)
  double ki = 0.0;                     // effort per unit error-time
  double kd = 0.0;                     // effort per unit error rate
  double derivative_cutoff_hz = 0.0;   // 0 = unfiltered
  double back_calculation_gain = 1.0;  // 1/s scale of the anti-windup (0 = plain clamping of the integral)
};

struct PidState {
  double integral = 0.0;             // integral of the error [unit s]
  double filtered_derivative = 0.0;  // unit/s
  double previous_error = 0.0;
  bool started = false;  // false until the first update (no derivative kick)
};

struct PidOutput {
  double unsaturated = 0.0;  // ff + P + I + D before limits
  double output = 0.0;       // clamped to [min, max]
  bool saturated = false;
};

// One controller update over a step of dt seconds. min < max are the effort
// limits (use +-infinity for none).
PidOutput pidUpdate(const PidGains& gains, PidState& state, double error, double dt, double feedforward, double min,
                    double max);

// The same with the error rate given rather than differentiated (velocity-
// error form): the simulator passes commanded minus measured velocity, which
// is exact where a difference of the position error would add a step's lag
// and amplify measurement noise. The low-pass still applies; on the first
// update the filter starts at `error_rate` (nothing to kick).
PidOutput pidUpdateWithRate(const PidGains& gains, PidState& state, double error, double error_rate, double dt,
                            double feedforward, double min, double max);

// The stable PD's update (Tan, Liu and Turk 2011; equations in
// engine/simulation/closed_loop.hpp) in two halves, because it depends on
// the acceleration qdd that the command itself causes: stablePdTerms gives
// the command as u = base - acceleration_gain * qdd, the caller solves its
// dynamics for qdd, and stablePdCommit stores the state for that qdd.
// `error` = q_ref - q now; `step_rate_error` = the reference's rate over the
// step minus qd now. With the semi-implicit integrator (qd+ = qd + dt qdd,
// q+ = q + dt qd+) the errors at the end of the step are
//   e+ = error + dt step_rate_error - dt^2 qdd,  e'+ = step_rate_error - dt qdd
// and u = Kp e+ + Ki int(e) + Kd e'+. The derivative low-pass, if any,
// filters e'+ (a filter weakens the implicit damping as it weakens the
// derivative).
struct StablePdTerms {
  double base = 0.0;               // u for qdd = 0
  double acceleration_gain = 0.0;  // (Kp dt + Kd alpha) dt: command per unit predicted acceleration
};
StablePdTerms stablePdTerms(const PidGains& gains, const PidState& state, double error, double step_rate_error,
                            double dt);
// hold_integral: the command saturated in the direction the error pushes
// (conditional integration, as the explicit PID does first).
void stablePdCommit(const PidGains& gains, PidState& state, double error, double step_rate_error,
                    double predicted_acceleration, double dt, bool hold_integral);

}  // namespace stewart
