#include "engine/control/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace stewart {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Pid, ProportionalOnlyIsGainTimesErrorPlusFeedforward) {
  PidGains g;
  g.kp = 3.0;
  PidState s;
  const PidOutput out = pidUpdate(g, s, 0.2, 1e-3, 0.25, -kInf, kInf);
  EXPECT_NEAR(out.output, 3.0 * 0.2 + 0.25, 1e-15);
  EXPECT_FALSE(out.saturated);
  EXPECT_TRUE(s.started);
}

TEST(Pid, IntegralAccumulatesKiTimesErrorTimesDt) {
  PidGains g;
  g.ki = 2.0;
  PidState s;
  PidOutput out;
  for (int k = 0; k < 10; ++k) out = pidUpdate(g, s, 0.5, 0.01, 0.0, -kInf, kInf);
  // 10 steps of ki e dt = 2 * 0.5 * 0.01; only rounding separates them.
  EXPECT_NEAR(out.output, 10 * 2.0 * 0.5 * 0.01, 1e-14);
  EXPECT_NEAR(s.integral, 0.05, 1e-15);
}

TEST(Pid, NoDerivativeKickOnTheFirstUpdate) {
  PidGains g;
  g.kd = 50.0;
  PidState s;
  EXPECT_EQ(pidUpdate(g, s, 5.0, 1e-3, 0.0, -kInf, kInf).output, 0.0);
  // The second update sees the change only.
  EXPECT_NEAR(pidUpdate(g, s, 5.001, 1e-3, 0.0, -kInf, kInf).output, 50.0 * 1.0, 1e-9);
}

TEST(Pid, FilteredDerivativeOfARampSettlesToKdTimesSlope) {
  PidGains g;
  g.kd = 2.0;
  g.derivative_cutoff_hz = 20.0;  // tau = 8 ms
  PidState s;
  const double slope = 0.3, dt = 1e-3;
  PidOutput out;
  for (int k = 0; k <= 1000; ++k) out = pidUpdate(g, s, slope * k * dt, dt, 0.0, -kInf, kInf);
  // After 1 s = 125 filter time constants the lag term is ~e^-125: only the
  // rounding of the differences (~1e-13 relative) remains.
  EXPECT_NEAR(out.output, g.kd * slope, 1e-9);
}

TEST(Pid, RateFormStartsTheFilterAtTheGivenRate) {
  PidGains g;
  g.kd = 4.0;
  g.derivative_cutoff_hz = 5.0;
  PidState s;
  EXPECT_NEAR(pidUpdateWithRate(g, s, 0.0, 0.25, 1e-3, 0.0, -kInf, kInf).output, 1.0, 1e-15);
  // A constant rate keeps it there (the filter has nothing to follow).
  EXPECT_NEAR(pidUpdateWithRate(g, s, 0.0, 0.25, 1e-3, 0.0, -kInf, kInf).output, 1.0, 1e-15);
}

// The derivative filter's step response: the error rate steps from 0 to 1 and
// the filtered derivative follows 1 - exp(-t / tau) with tau = 1 / (2 pi fc),
// exactly at every sample (the filter is the exact discretisation), so a
// filter of another time constant (twice as slow: 0.393 instead of 0.632 at
// t = tau) cannot pass.
TEST(Pid, Issue14Case12_DerivativeFilterStepResponseHasTheDocumentedTimeConstant) {
  PidGains g;
  g.kd = 1.0;
  g.derivative_cutoff_hz = 10.0;
  const double tau = 1.0 / (2.0 * std::numbers::pi * g.derivative_cutoff_hz);  // 15.9 ms
  const double dt = tau / 40.0;
  // Rate form: the filter starts at rate 0, then the rate is 1 from the second update on.
  PidState rate_state;
  pidUpdateWithRate(g, rate_state, 0.0, 0.0, dt, 0.0, -kInf, kInf);
  // Difference form: a ramp of slope 1 starting after the first update is a rate step too.
  PidState ramp_state;
  pidUpdate(g, ramp_state, 0.0, dt, 0.0, -kInf, kInf);
  for (int k = 1; k <= 120; ++k) {
    const double t = k * dt;
    const double expected = 1.0 - std::exp(-t / tau);
    EXPECT_NEAR(pidUpdateWithRate(g, rate_state, 0.0, 1.0, dt, 0.0, -kInf, kInf).output, expected, 1e-12) << t;
    EXPECT_NEAR(pidUpdate(g, ramp_state, t, dt, 0.0, -kInf, kInf).output, expected, 1e-9) << t;
  }
  // At one time constant the response is at 1 - 1/e = 63.2 %.
  PidState at_tau;
  pidUpdateWithRate(g, at_tau, 0.0, 0.0, tau, 0.0, -kInf, kInf);
  EXPECT_NEAR(pidUpdateWithRate(g, at_tau, 0.0, 1.0, tau, 0.0, -kInf, kInf).output, 1.0 - std::exp(-1.0), 1e-12);
  // Without a cutoff the derivative is not filtered at all.
  g.derivative_cutoff_hz = 0.0;
  PidState unfiltered;
  pidUpdateWithRate(g, unfiltered, 0.0, 0.0, dt, 0.0, -kInf, kInf);
  EXPECT_EQ(pidUpdateWithRate(g, unfiltered, 0.0, 1.0, dt, 0.0, -kInf, kInf).output, 1.0);
}

// Saturated at +1 for 10 s with error +5, then the error turns to -0.5: how
// long until the output leaves +1?
double secondsToLeaveSaturation(const PidGains& g) {
  PidState s;
  const double dt = 1e-3;
  for (int k = 0; k < 10000; ++k) EXPECT_TRUE(pidUpdate(g, s, 5.0, dt, 0.0, -1.0, 1.0).saturated);
  for (int k = 1; k <= 200000; ++k)
    if (pidUpdate(g, s, -0.5, dt, 0.0, -1.0, 1.0).output < 1.0) return k * dt;
  return kInf;
}

TEST(Pid, AntiWindupLetsTheOutputLeaveSaturationPromptly) {
  PidGains g;
  g.kp = 1.0;
  g.ki = 10.0;
  // A plain integrator would hold 5 * 10 s = 50 in its integral, an output of
  // 1 * -0.5 + 10 * I that stays above 1 until I < 0.15, i.e. for
  // (50 - 0.15) / 0.5 = 99.7 s after the sign change.
  const double plain_seconds = (5.0 * 10.0 - (1.0 + 0.5) / 10.0) / 0.5;
  EXPECT_GT(plain_seconds, 99.0);
  // Back-calculation holds the integral where the output just meets the
  // limit, so the sign change takes the output out within a step or two.
  g.back_calculation_gain = 1.0;
  EXPECT_LE(secondsToLeaveSaturation(g), 0.002);
  // Plain clamping (no back-calculation) stops integrating as well.
  g.back_calculation_gain = 0.0;
  EXPECT_LE(secondsToLeaveSaturation(g), 0.002);
}

TEST(Pid, BackCalculationUnwindsTheIntegralToTheLimitButNotPastZero) {
  PidGains g;
  g.kp = 1.0;
  g.ki = 10.0;
  g.back_calculation_gain = 1.0;
  PidState s;
  // Wind up unsaturated: I = 0.05 * 1 s = 0.05, output 0.05 + 10 * 0.05 = 0.55.
  for (int k = 0; k < 1000; ++k) pidUpdate(g, s, 0.05, 1e-3, 0.0, -1.0, 1.0);
  EXPECT_NEAR(s.integral, 0.05, 1e-12);
  // Feed-forward 0.8 now: 0.8 + 0.05 + 10 I meets the limit 1 at I = 0.015;
  // after 20 back-calculation time constants only e^-20 of the gap is left.
  for (int k = 0; k < 20000; ++k) pidUpdate(g, s, 0.05, 1e-3, 0.8, -1.0, 1.0);
  EXPECT_NEAR(s.integral, 0.015, 1e-9);
  // P alone above the limit: the integral unwinds to zero and stops there
  // (meeting the limit would need I = -0.4, a bias that would outlast the
  // saturation).
  for (int k = 0; k < 20000; ++k) pidUpdate(g, s, 5.0, 1e-3, 0.0, -1.0, 1.0);
  EXPECT_NEAR(s.integral, 0.0, 1e-9);
  EXPECT_GE(s.integral, 0.0);
}

struct StepResponse {
  double overshoot = 0.0;      // fraction of the step
  double peak_time = 0.0;      // s
  double settled_after = 0.0;  // s: last time |x - step| > 2 % of the step
};

// Unit mass x'' = u under the PID (rate form or differentiated error), step
// of 1 mm at t = 0, semi-implicit Euler at 0.1 ms.
StepResponse unitMassStep(const PidGains& g, bool rate_form) {
  const double step = 1e-3, dt = 1e-4;
  PidState s;
  double x = 0.0, v = 0.0;
  StepResponse r;
  double peak = 0.0;
  for (int k = 0; k < 30000; ++k) {
    const double t = k * dt;
    const double e = step - x;
    const double u = rate_form ? pidUpdateWithRate(g, s, e, -v, dt, 0.0, -kInf, kInf).output
                               : pidUpdate(g, s, e, dt, 0.0, -kInf, kInf).output;
    v += u * dt;
    x += v * dt;
    if (x > peak) {
      peak = x;
      r.peak_time = t + dt;
    }
    if (std::abs(x - step) > 0.02 * step) r.settled_after = t + dt;
  }
  r.overshoot = (peak - step) / step;
  return r;
}

TEST(Pid, ClosedLoopOnAUnitMassHasTheDesignedOvershoot) {
  // m = 1 kg, x'' = kp e + kd e' with e = r - x: x'' + kd x' + kp x = kp r.
  // kp = 100 -> wn = 10 rad/s; kd = 10 = 2 zeta wn -> zeta = 0.5.
  // Overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = exp(-1.8138) = 16.30 %,
  // peak at pi / (wn sqrt(1 - zeta^2)) = 0.3628 s, 2 % envelope
  // exp(-zeta wn t) / sqrt(1 - zeta^2) < 0.02 from t = 0.811 s.
  PidGains g;
  g.kp = 100.0;
  g.kd = 10.0;
  const double zeta = 0.5, wn = 10.0;
  const double expected_overshoot = std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
  const double expected_peak_time = std::numbers::pi / (wn * std::sqrt(1.0 - zeta * zeta));
  for (bool rate_form : {true, false}) {
    SCOPED_TRACE(rate_form ? "rate form" : "differentiated error");
    const StepResponse r = unitMassStep(g, rate_form);
    // Semi-implicit Euler at wn dt = 1e-3 moves the overshoot by O(wn dt)
    // (measured 0.01 percentage point): 0.1 point is the tolerance; the peak
    // time by about a step (0.2 ms measured, 1 ms allowed).
    EXPECT_NEAR(r.overshoot, expected_overshoot, 0.001);
    EXPECT_NEAR(r.peak_time, expected_peak_time, 0.001);
    // Last leaves the 2 % band at 0.807 s (the envelope bounds it by 0.811 s).
    EXPECT_LT(r.settled_after, 0.82);
    EXPECT_GT(r.settled_after, 0.5);  // and it does take its time: not overdamped
  }
}

}  // namespace
}  // namespace stewart
