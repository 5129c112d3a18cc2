#pragma once
// PID tuning on the simulated platform (engine/simulation): step and
// frequency responses of one actuator, automatic tuning by relay feedback
// (Astrom and Hagglund 1984) with the Ziegler-Nichols rules, and tuning by
// optimisation of a weighted ISE on a trajectory with overshoot and
// saturation penalties (Nelder-Mead on log-gains). Every experiment runs the
// full closed-chain simulation: one actuator is excited, the others hold
// their home value under their own PID, as on the real machine.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "engine/control/pid.hpp"
#include "engine/model/model.hpp"
#include "engine/simulation/simulate.hpp"
#include "engine/trajectory/pose_trajectory.hpp"

namespace stewart {

struct StepResponseOptions {
  int actuator = 0;           // 0-based
  double amplitude = 0.0;     // m or rad; 0 = 2 % of the actuator's range
  double duration_s = 1.0;    // after the step
  double settle_band = 0.02;  // settling within 2 % of the step
};

struct StepResponse {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  double amplitude = 0.0;           // m or rad
  double rise_time_s = 0.0;         // 10 % -> 90 %; NaN if never reached
  double overshoot = 0.0;           // fraction of the step beyond it (0.1 = 10 %)
  double settling_time_s = 0.0;     // last time outside the band; NaN if it never settles
  double steady_state_error = 0.0;  // m or rad, mean over the last 10 %
  double peak_effort = 0.0;         // N or N m
  std::vector<double> time;         // s from the step
  std::vector<double> response;     // actuator position minus its home value
  std::vector<double> effort;       // delivered effort
};

// Step of `amplitude` on one actuator from home, without feed-forward except
// the static load at home (so the response shows the PID alone). The rate
// reference is 0 (derivative on the measurement: no derivative kick). Where
// kd dt exceeds half an actuator's inertia the feedback is made implicit as
// in simulateTrajectory (base.control.discretisation).
StepResponse stepResponse(const Model& model, const std::vector<PidGains>& gains, const StepResponseOptions& options,
                          const SimulationOptions& base = {});

struct FrequencyResponseOptions {
  int actuator = 0;
  std::vector<double> frequencies_hz;  // empty: 12 log-spaced from 0.2 Hz to 20 Hz
  double amplitude = 0.0;              // m or rad; 0 = 0.5 % of the range
  int cycles = 4;                      // measured cycles per frequency, after 2 to settle
};

struct FrequencyPoint {
  double frequency_hz = 0.0;
  double gain = 0.0;  // |actual / commanded|
  double gain_db = 0.0;
  double phase_deg = 0.0;  // phase of actual relative to the command (negative = lag)
};

struct FrequencyResponse {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  std::vector<FrequencyPoint> points;
  double bandwidth_hz = 0.0;  // first frequency where the gain falls below -3 dB (interpolated); NaN if none
};

// Closed-loop frequency response of one actuator by sine dwells: the gain and
// phase of the first harmonic (least-squares fit of sin and cos) of the
// actuator's position against its command. As in stepResponse the rate
// reference is 0 (derivative on the measurement), so this is the transfer
// function whose step response stepResponse shows.
FrequencyResponse frequencyResponse(const Model& model, const std::vector<PidGains>& gains,
                                    const FrequencyResponseOptions& options, const SimulationOptions& base = {});

struct RelayOptions {
  int actuator = 0;
  double relay_amplitude = 0.0;  // effort (N or N m); 0 = 10 % of max_force, or of the static load if unlimited
  // m or rad; 0 = none. The actuators are inertias (phase never -180 deg), so
  // without hysteresis the relay chatters at the step rate; ~0.01 rad works
  // for the example platforms.
  double hysteresis = 0.0;
  double duration_s = 4.0;  // the last half is measured
};

struct RelayTuning {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  double oscillation_amplitude = 0.0;  // m or rad (half peak-to-peak)
  double ultimate_period_s = 0.0;      // Tu
  double ultimate_gain = 0.0;          // Ku = 4 d / (pi a)
  PidGains gains;                      // Ziegler-Nichols PID: Kp 0.6 Ku, Ti Tu/2, Td Tu/8
  bool converged = false;              // a sustained oscillation was found
};

// Relay feedback on one actuator (the others hold under `hold_gains`), about
// its home value with the static load fed forward.
RelayTuning relayTune(const Model& model, const std::vector<PidGains>& hold_gains, const RelayOptions& options,
                      const SimulationOptions& base = {});

// Relay auto-tuning with the one policy every front end uses (the `tune`
// job, the GUI's PID tuning panel): a hysteresis of 0 becomes 0.5 % of the
// actuator's range (without one the relay chatters at the step rate on
// these nearly pure-inertia loops); where the relay amplitude was left at 0
// (10 % of the force limit) and that relay does not converge, it is retried
// at 50 % of the force limit over at least 8 s.
struct AutoTuning {
  RelayTuning result;  // the converged attempt, else the first one
  RelayOptions used;   // the options of `result`, defaults filled in
  std::string note;    // why a retry was made; empty if none
};
AutoTuning autoTune(const Model& model, const std::vector<PidGains>& hold_gains, const RelayOptions& options,
                    const SimulationOptions& base = {});

struct GainOptimisationOptions {
  double weight_ise = 1.0;          // on the ISE of the position error, normalised by the initial gains' ISE
  double weight_overshoot = 1.0;    // on the step overshoot fraction (step on actuator 0)
  double weight_saturation = 10.0;  // on the fraction of time any actuator saturates
  int max_evaluations = 40;
  double window_s = 0.0;         // simulate the first window_s seconds of the trajectory (0 = all)
  double step_duration_s = 0.5;  // length of the overshoot step (stepResponse, default amplitude)
};

struct GainOptimisation {
  PidGains initial, best;  // applied to every actuator
  double initial_cost = 0.0, best_cost = 0.0;
  int evaluations = 0;
  std::vector<double> cost_history;  // best cost after each evaluation
  std::string message;
};

// Minimises  w_ise ISE/ISE_0 + w_os overshoot + w_sat saturated_fraction  over
// (kp, ki, kd) shared by every actuator, starting from `initial`.
using TuningProgress = std::function<void(double fraction)>;
GainOptimisation optimiseGains(const Model& model, const PoseTrajectory& trajectory, const PidGains& initial,
                               const GainOptimisationOptions& options, const SimulationOptions& base = {},
                               const TuningProgress& progress = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace stewart
