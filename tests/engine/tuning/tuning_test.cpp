#include "engine/tuning/tuning.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include "engine/core/error.hpp"
#include "engine/project/project.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart {
namespace {

Project exampleProject(const std::string& name) {
  return loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / (name + ".json"));
}

// The organ crank under the paper gains is a PD loop on a crank of effective
// inertia m ~ 1e-4 kg m^2: m s^2 + Kd s + Kp with Kd^2 >> 4 m Kp, so one pole
// at Kp / Kd = 10 rad/s dominates (the other near Kd / m ~ 5e5 rad/s). With
// the derivative on the measurement the step and frequency responses are
// those of T = Kp / (m s^2 + Kd s + Kp) ~ 1 / (1 + s Kd / Kp).
constexpr double kOrganPole = 500.0 / 50.0;  // rad/s

TEST(TuningStep, OrganCrankReachesTheStepAndAHigherKpRisesFaster) {
  const Project project = exampleProject("organ_breathing");
  StepResponseOptions options;
  options.duration_s = 0.5;  // 5 time constants of the dominant pole
  const StepResponse paper = stepResponse(project.model, {paper001Gains()}, options);
  ASSERT_EQ(paper.status, SimulationStatus::Completed) << paper.message;
  EXPECT_NEAR(paper.amplitude, 0.02 * std::numbers::pi, 1e-12);  // 2 % of the 180 deg range
  EXPECT_LT(std::abs(paper.steady_state_error), 0.05 * paper.amplitude);
  // First-order rise time ln(9) / pole = 0.22 s; 20 % covers the fast pole
  // and the coupling to the other five cranks (measured 0.214 s).
  EXPECT_NEAR(paper.rise_time_s, std::log(9.0) / kOrganPole, 0.2 * std::log(9.0) / kOrganPole);
  EXPECT_LT(paper.overshoot, 0.02);  // overdamped: none but the integral's trace (measured 0.3 %)
  EXPECT_TRUE(std::isfinite(paper.settling_time_s));
  EXPECT_GT(paper.peak_effort, 0.0);
  EXPECT_LE(paper.peak_effort, project.model.actuator_limits[0].max_force + 1e-12);

  double previous_rise = paper.rise_time_s;
  for (double kp : {1000.0, 2000.0}) {
    PidGains stiffer = paper001Gains();
    stiffer.kp = kp;
    const StepResponse r = stepResponse(project.model, {stiffer}, options);
    ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
    // The pole kp / kd doubles: the rise time should halve; 0.7 leaves room.
    EXPECT_LT(r.rise_time_s, 0.7 * previous_rise) << "kp " << kp;
    EXPECT_LT(std::abs(r.steady_state_error), 0.05 * r.amplitude);
    previous_rise = r.rise_time_s;
  }
  std::printf("[organ step] rise %.4g s, overshoot %.3g, settling %.4g s, sse %.3g rad; kp 2000: rise %.4g s\n",
              paper.rise_time_s, paper.overshoot, paper.settling_time_s, paper.steady_state_error, previous_rise);
}

TEST(TuningFrequency, OrganCrankFollowsSlowSinesAndRollsOffAboveItsPole) {
  const Project project = exampleProject("organ_breathing");
  FrequencyResponseOptions options;
  options.frequencies_hz = {0.2, 0.7, 1.5, 3.0, 6.0, 12.0};
  options.cycles = 1;  // a sine dwell is clean here: one cycle after two settling ones
  const FrequencyResponse f = frequencyResponse(project.model, {paper001Gains()}, options);
  ASSERT_EQ(f.status, SimulationStatus::Completed) << f.message;
  ASSERT_EQ(f.points.size(), 6u);
  EXPECT_NEAR(f.points[0].gain_db, 0.0, 1.0);  // first order: -0.07 dB at 0.2 Hz
  // -3 dB of the first-order model at 10 rad/s = 1.59 Hz; 25 % for the fast
  // pole and the coupling (measured 1.40 Hz).
  const double pole_hz = kOrganPole / (2.0 * std::numbers::pi);
  ASSERT_TRUE(std::isfinite(f.bandwidth_hz));
  EXPECT_NEAR(f.bandwidth_hz, pole_hz, 0.25 * pole_hz);
  for (std::size_t k = 1; k < f.points.size(); ++k) {
    EXPECT_LT(f.points[k].phase_deg, f.points[k - 1].phase_deg) << f.points[k].frequency_hz << " Hz";
    if (f.points[k - 1].frequency_hz >= f.bandwidth_hz) {
      EXPECT_LT(f.points[k].gain_db, f.points[k - 1].gain_db) << f.points[k].frequency_hz << " Hz";
    }
  }
  EXPECT_LT(f.points.back().gain_db, -12.0);     // first order: -17.6 dB at 12 Hz
  EXPECT_GT(f.points.back().phase_deg, -100.0);  // and about -83 deg, not beyond a first order's -90 by much
  for (const FrequencyPoint& p : f.points)
    std::printf("[organ frequency] %.3g Hz: %.3f dB, %.1f deg\n", p.frequency_hz, p.gain_db, p.phase_deg);
  std::printf("[organ frequency] bandwidth %.4g Hz (first-order model %.4g Hz)\n", f.bandwidth_hz, pole_hz);
}

// Relay with hysteresis: the cranks and arms are inertias (with viscous
// friction on the lift), whose phase never reaches -180 deg, so the
// hysteresis sets the oscillation (describing function of a relay with
// hysteresis h: 4 d / (pi a) e^{-i asin(h/a)}); without it the relay chatters
// at the step rate.
void expectUsableZieglerNichols(const std::string& project_name, double hysteresis) {
  const Project project = exampleProject(project_name);
  const std::vector<PidGains> hold = defaultGains(project.model);
  RelayOptions options;
  options.hysteresis = hysteresis;
  options.duration_s = 3.0;
  const RelayTuning relay = relayTune(project.model, hold, options);
  ASSERT_EQ(relay.status, SimulationStatus::Completed) << relay.message;
  EXPECT_TRUE(relay.converged) << relay.message;
  EXPECT_GT(relay.ultimate_period_s, 0.0);
  EXPECT_GT(relay.oscillation_amplitude, hysteresis);  // the oscillation must clear the hysteresis band
  EXPECT_GT(relay.gains.kp, 0.0);
  EXPECT_GT(relay.gains.ki, 0.0);
  EXPECT_GT(relay.gains.kd, 0.0);
  EXPECT_NEAR(relay.gains.kp, 0.6 * relay.ultimate_gain, 1e-12 * relay.gains.kp);
  EXPECT_NEAR(relay.gains.ki * relay.ultimate_period_s / 2.0, relay.gains.kp, 1e-9 * relay.gains.kp);
  EXPECT_NEAR(relay.gains.kd * 8.0 / relay.ultimate_period_s, relay.gains.kp, 1e-9 * relay.gains.kp);
  std::vector<PidGains> tuned = hold;
  tuned[0] = relay.gains;  // the tuned actuator with its new gains, the others as they were
  StepResponseOptions step;
  step.duration_s = 1.0;
  const StepResponse r = stepResponse(project.model, tuned, step);
  ASSERT_EQ(r.status, SimulationStatus::Completed) << r.message;
  EXPECT_TRUE(std::isfinite(r.settling_time_s)) << "overshoot " << r.overshoot;
  EXPECT_LT(std::abs(r.steady_state_error), 0.02 * r.amplitude);  // settled within the 2 % band
  std::printf(
      "[%s relay h %.3g] %s; Ku %.4g, Tu %.4g s; Z-N kp %.4g ki %.4g kd %.4g; step: rise %.4g s, "
      "overshoot %.3g, settling %.4g s\n",
      project_name.c_str(), hysteresis, relay.message.c_str(), relay.ultimate_gain, relay.ultimate_period_s,
      relay.gains.kp, relay.gains.ki, relay.gains.kd, r.rise_time_s, r.overshoot, r.settling_time_s);
}

TEST(TuningRelay, OrganCrankGivesStableZieglerNicholsGains) {
  expectUsableZieglerNichols("organ_breathing", 0.01);
}

TEST(TuningRelay, LiftArmGivesStableZieglerNicholsGains) {
  expectUsableZieglerNichols("stewart_lift", 0.01);
}

// Independent estimate of the relay's point: the plant G of arm 1 from the
// closed-loop frequency response under the default PID (derivative on the
// measurement: T = P G / (1 + C G), P = Kp + Ki / s, C = P + Kd s, so
// G = T / (P - C T)). The relay oscillates where G(i w) = -1 / N(a), i.e.
// where the phase of G is -180 deg + asin(h / a) and |G| = 1 / Ku. The lift
// arm is used because its loop gain |C G| is near 1 there; on the organ crank
// Kd dominates so heavily (|C G| ~ 5000) that T hides G.
TEST(TuningRelay, LiftArmAgreesWithTheFrequencyResponsePlant) {
  const Project project = exampleProject("stewart_lift");
  const std::vector<PidGains> hold = defaultGains(project.model);
  RelayOptions relay_options;
  relay_options.hysteresis = 0.01;
  relay_options.duration_s = 3.0;
  const RelayTuning relay = relayTune(project.model, hold, relay_options);
  ASSERT_TRUE(relay.converged) << relay.message;
  const double relay_hz = 1.0 / relay.ultimate_period_s;
  const double target_phase =
      -180.0 + std::asin(relay_options.hysteresis / relay.oscillation_amplitude) * 180.0 / std::numbers::pi;

  FrequencyResponseOptions options;
  for (double s : {0.5, 0.7, 1.0, 1.4, 2.0}) options.frequencies_hz.push_back(s * relay_hz);
  options.cycles = 4;
  // The relay's amplitude, so that friction weighs the same in both.
  options.amplitude = relay.oscillation_amplitude;
  const FrequencyResponse f = frequencyResponse(project.model, hold, options);
  ASSERT_EQ(f.status, SimulationStatus::Completed) << f.message;
  const PidGains& g = hold[0];
  std::vector<double> plant_phase, plant_gain;
  for (const FrequencyPoint& p : f.points) {
    const double w = 2.0 * std::numbers::pi * p.frequency_hz;
    const std::complex<double> T = std::polar(p.gain, p.phase_deg * std::numbers::pi / 180.0);
    const std::complex<double> P(g.kp, -g.ki / w), C = P + std::complex<double>(0.0, g.kd * w);
    const std::complex<double> G = T / (P - C * T);
    double phase = std::arg(G) * 180.0 / std::numbers::pi;
    if (phase > 0.0) phase -= 360.0;  // an inertia's plant lags by 90 to 270 deg
    plant_phase.push_back(phase);
    plant_gain.push_back(std::abs(G));
    std::printf("[lift plant] %.4g Hz: |G| %.4g rad per N m, phase %.1f deg\n", p.frequency_hz, std::abs(G), phase);
  }
  // The frequency where the plant's phase passes target_phase (log-interpolated).
  double crossing_hz = std::numeric_limits<double>::quiet_NaN(), gain_there = crossing_hz;
  for (std::size_t k = 1; k < plant_phase.size(); ++k)
    if ((plant_phase[k - 1] - target_phase) * (plant_phase[k] - target_phase) <= 0.0) {
      const double s = (target_phase - plant_phase[k - 1]) / (plant_phase[k] - plant_phase[k - 1]);
      const double f0 = f.points[k - 1].frequency_hz, f1 = f.points[k].frequency_hz;
      crossing_hz = f0 * std::pow(f1 / f0, s);
      gain_there = plant_gain[k - 1] * std::pow(plant_gain[k] / plant_gain[k - 1], s);
      break;
    }
  ASSERT_TRUE(std::isfinite(crossing_hz)) << "the plant's phase never passes " << target_phase << " deg";
  const double ku_from_plant = 1.0 / gain_there;
  std::printf("[lift relay vs plant] relay %.4g Hz, Ku %.4g; plant at %.1f deg: %.4g Hz, 1/|G| %.4g\n", relay_hz,
              relay.ultimate_gain, target_phase, crossing_hz, ku_from_plant);
  // The describing function keeps the first harmonic only and the drive's
  // break-away friction is amplitude dependent: a factor of 1.5 either way.
  EXPECT_GT(crossing_hz / relay_hz, 1.0 / 1.5);
  EXPECT_LT(crossing_hz / relay_hz, 1.5);
  EXPECT_GT(ku_from_plant / relay.ultimate_gain, 1.0 / 1.5);
  EXPECT_LT(ku_from_plant / relay.ultimate_gain, 1.5);
}

PoseTrajectory organBreathing(const Project& project) {
  return buildTrajectory(project.model, findTrajectory(project, "breathing_model")).trajectory;
}

TEST(TuningOptimise, ImprovesOnThePaperGainsOverAShortWindow) {
  const Project project = exampleProject("organ_breathing");
  GainOptimisationOptions options;
  options.window_s = 1.5;
  options.max_evaluations = 15;
  options.step_duration_s = 0.3;
  int progress_calls = 0;
  double last_fraction = 0.0;
  const GainOptimisation o =
      optimiseGains(project.model, organBreathing(project), paper001Gains(), options, {}, [&](double fraction) {
        ++progress_calls;
        last_fraction = fraction;
      });
  EXPECT_EQ(o.evaluations, 15) << o.message;
  ASSERT_EQ(o.cost_history.size(), 15u);
  EXPECT_EQ(progress_calls, 15);
  EXPECT_DOUBLE_EQ(last_fraction, 1.0);
  EXPECT_TRUE(std::isfinite(o.initial_cost));
  EXPECT_EQ(o.cost_history.front(), o.initial_cost);
  EXPECT_LE(o.best_cost, o.initial_cost);
  for (std::size_t k = 1; k < o.cost_history.size(); ++k) EXPECT_LE(o.cost_history[k], o.cost_history[k - 1]);
  EXPECT_EQ(o.cost_history.back(), o.best_cost);
  EXPECT_GT(o.best.kp, 0.0);
  EXPECT_GT(o.best.ki, 0.0);  // the initial ki > 0 is optimised, in log space, so stays positive
  std::printf("[organ optimisation] %s; best kp %.4g ki %.4g kd %.4g (paper 500 0.1 50)\n", o.message.c_str(),
              o.best.kp, o.best.ki, o.best.kd);
}

TEST(TuningOptimise, ACancelSetBeforeTheStartReturnsAtOnce) {
  const Project project = exampleProject("organ_breathing");
  GainOptimisationOptions options;
  options.window_s = 1.0;
  options.max_evaluations = 15;
  const std::atomic<bool> cancel{true};
  const GainOptimisation o =
      optimiseGains(project.model, organBreathing(project), paper001Gains(), options, {}, {}, &cancel);
  EXPECT_LE(o.evaluations, 1);
  EXPECT_EQ(o.best.kp, 500.0);
  EXPECT_NE(o.message.find("cancelled"), std::string::npos) << o.message;
}

TEST(TuningOptimise, AZeroIntegralGainStaysZero) {
  const Project project = exampleProject("organ_breathing");
  GainOptimisationOptions options;
  options.window_s = 0.5;
  options.max_evaluations = 4;
  options.step_duration_s = 0.2;
  PidGains pd = paper001Gains();
  pd.ki = 0.0;
  const GainOptimisation o = optimiseGains(project.model, organBreathing(project), pd, options);
  EXPECT_EQ(o.evaluations, 4);
  EXPECT_EQ(o.best.ki, 0.0);
}

TEST(TuningErrors, BadInputIsReported) {
  const Project project = exampleProject("organ_breathing");
  StepResponseOptions step;
  step.actuator = 6;  // the organ platform has 0..5
  EXPECT_THROW(stepResponse(project.model, {paper001Gains()}, step), InputError);
  EXPECT_THROW(stepResponse(project.model, std::vector<PidGains>(2, paper001Gains()), {}), InputError);
  PidGains no_kp = paper001Gains();
  no_kp.kp = 0.0;
  EXPECT_THROW(optimiseGains(project.model, organBreathing(project), no_kp, {}), InputError);
}

// On the heavy DLR platform a relay of 10 % of the 20 kN limit drifts (no
// steady oscillation); autoTune, which the tune job and the GUI both run,
// retries at 50 % and gets Ziegler-Nichols gains.
TEST(TuningAutoTune, RetriesALargerRelayOnTheHeavyHexapod) {
  const Project dlr = exampleProject("dlr_8dof");
  const std::vector<PidGains> hold = defaultGains(dlr.model);
  RelayOptions options;
  options.actuator = 0;
  const AutoTuning tuning = autoTune(dlr.model, hold, options);
  const RelayTuning& r = tuning.result;
  ASSERT_TRUE(r.converged) << r.message;
  const ActuatorLimits& limits = dlr.model.actuator_limits[0];
  EXPECT_DOUBLE_EQ(tuning.used.hysteresis, 0.005 * (limits.max - limits.min));
  EXPECT_DOUBLE_EQ(tuning.used.relay_amplitude, 0.5 * limits.max_force);
  EXPECT_GE(tuning.used.duration_s, 8.0);
  EXPECT_NE(tuning.note.find("retried at 50 %"), std::string::npos) << tuning.note;
  EXPECT_GT(r.ultimate_period_s, 0.0);
  EXPECT_NEAR(r.gains.kp, 0.6 * r.ultimate_gain, 1e-9 * r.gains.kp);
  EXPECT_NEAR(r.gains.ki, r.gains.kp / (r.ultimate_period_s / 2.0), 1e-9 * r.gains.ki);
  EXPECT_NEAR(r.gains.kd, r.gains.kp * r.ultimate_period_s / 8.0, 1e-9 * r.gains.kd);
  // A relay given explicitly is not retried.
  options.relay_amplitude = 2000.0;
  const AutoTuning once = autoTune(dlr.model, hold, options);
  EXPECT_DOUBLE_EQ(once.used.relay_amplitude, 2000.0);
  EXPECT_TRUE(once.note.empty());
  EXPECT_FALSE(once.result.converged);
}

}  // namespace
}  // namespace stewart
