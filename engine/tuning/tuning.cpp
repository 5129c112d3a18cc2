#include "engine/tuning/tuning.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>

#include "engine/control/actuator_model.hpp"
#include "engine/core/error.hpp"
#include "engine/dynamics/inverse_dynamics.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/simulation/bullet_platform.hpp"

namespace stewart {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string formatted(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[240];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

// ---- The single-actuator experiment ---------------------------------------

// The command of the excited actuator: offset from its home value and its rate.
struct CommandSample {
  double offset = 0.0;  // m or rad
  double rate = 0.0;    // m/s or rad/s (the PID's error-rate reference)
};
using ActuatorCommand = std::function<CommandSample(double t)>;

struct Experiment {
  int actuator = 0;
  ActuatorCommand command;
  double duration_s = 1.0;
  bool relay = false;            // the excited actuator under relay feedback instead of its PID
  double relay_amplitude = 0.0;  // controller-side effort
  double hysteresis = 0.0;       // m or rad
};

// What the run recorded, every step, for the excited actuator.
struct ExperimentRecord {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  std::vector<double> time, command, position, effort;  // position and command relative to home
  long steps = 0;
  long saturated_steps = 0;  // steps in which any actuator's limit cut its command
};

void checkActuator(const Model& model, int actuator, const char* what) {
  if (actuator < 0 || actuator >= model.legCount())
    throw InputError(std::string(what) + ": actuator " + std::to_string(actuator) + " out of range (the model has " +
                     std::to_string(model.legCount()) + ", 0-based)");
}

std::vector<PidGains> resolvedGains(const Model& model, const std::vector<PidGains>& gains, const char* what) {
  if (gains.empty()) return defaultGains(model);
  if (gains.size() != 1 && static_cast<int>(gains.size()) != model.legCount())
    throw InputError(std::string(what) + ": " + std::to_string(gains.size()) + " gain sets for " +
                     std::to_string(model.legCount()) + " actuators (give one per actuator, or one for all)");
  return gains;
}

const PidGains& gainsOf(const std::vector<PidGains>& gains, int i) {
  return gains.size() == 1 ? gains[0] : gains[i];
}

double actuatorRange(const Model& model, int i) {
  return model.actuator_limits[i].max - model.actuator_limits[i].min;
}

// The static load at home: inverse dynamics at rest, at the mechanism (arm
// side) and for the serial axes.
InverseDynamicsResult staticLoadAtHome(const Model& model, const SimulationOptions& base) {
  InverseDynamicsOptions gravity;
  gravity.gravity = base.physics.gravity;
  PlatformMotion rest;
  rest.pose = model.home;
  InverseDynamicsResult id = inverseDynamics(model, rest, {}, gravity);
  if (!id.valid) throw InputError("tuning: the static load at the home pose cannot be computed: " + id.failure);
  return id;
}

LoopSettings loopSettings(const std::vector<PidGains>& gains, const SimulationOptions& base) {
  LoopSettings l;
  l.physics = base.physics;
  l.control = base.control;
  l.control.gains = gains;
  l.actuated = true;
  return l;
}

// A single-actuator experiment on the closed-loop stepper (closed_loop.hpp),
// the one simulateTrajectory runs: every actuator holds its home value with
// the static load at home fed forward, the excited one follows the
// experiment's command (or is driven by the relay instead of its controller).
class ActuatorExperiment {
 public:
  ActuatorExperiment(const Model& model, const std::vector<PidGains>& gains, const SimulationOptions& base)
      : model_(model), base_(base), n_(model.legCount()), loop_(model, loopSettings(gains, base), model.home) {
    if (!actuatorCoordinates(model, model.home, q_home_))
      throw InputError("tuning: the home pose cannot be assembled (a leg cannot close)");
    const InverseDynamicsResult id = staticLoadAtHome(model, base);
    reference_.position = q_home_;
    reference_.velocity = reference_.acceleration = VecN::Zero(n_);
    for (int k = 0; k < static_cast<int>(model.serial_axes.size()) && k < static_cast<int>(id.axes.size()); ++k)
      reference_.axis_feedforward.push_back(id.axes[k].joint_torque);
    ActuatorDriveState at_rest;
    static_command_.resize(n_);
    for (int i = 0; i < n_; ++i)
      static_command_[i] = commandForEffort(model, i, id.actuator_efforts[i], 0.0, 0.0, at_rest);
    reference_.feedforward_command.resize(n_);
    for (int i = 0; i < n_; ++i) reference_.feedforward_command[i] = static_command_[i];
  }

  // Controller-side static load of actuator i.
  double staticCommand(int i) const { return static_command_[i]; }

  ExperimentRecord run(const Experiment& e, const std::atomic<bool>* cancel) {
    const double dt = base_.physics.step_s;
    const long steps = std::max(1L, std::lround(e.duration_s / dt));
    ExperimentRecord r;
    for (std::vector<double>* v : {&r.time, &r.command, &r.position, &r.effort}) v->reserve(steps + 1);
    if (e.relay) reference_.open_loop_command = VecN::Constant(n_, kNaN);
    double relay_sign = 1.0;  // starts pushing towards +q
    const int j = e.actuator;
    for (long k = 0; k <= steps; ++k) {
      const double t = k * dt;
      const PlatformPhysicsState s = loop_.state();
      if (const auto stop = loopStop(s, t, base_.loop_drift_tolerance_m, cancel)) {
        r.status = stop->cancelled ? SimulationStatus::Cancelled : SimulationStatus::Diverged;
        r.message = stop->message;
        break;
      }
      const CommandSample c = e.command(t);
      reference_.position[j] = q_home_[j] + c.offset;
      reference_.velocity[j] = c.rate;
      const double position = s.actuator_positions[j] - q_home_[j];
      if (e.relay) {
        const double error = c.offset - position;
        if (error > e.hysteresis) relay_sign = 1.0;
        if (error < -e.hysteresis) relay_sign = -1.0;
        reference_.open_loop_command[j] = static_command_[j] + e.relay_amplitude * relay_sign;
      }
      r.time.push_back(t);
      r.command.push_back(c.offset);
      r.position.push_back(position);
      if (k == steps) {
        r.effort.push_back(loop_.output().effort[j]);
        break;
      }
      loop_.step(t, reference_);
      r.effort.push_back(loop_.output().effort[j]);
      if (loop_.output().any_saturated) ++r.saturated_steps;
      r.steps = k + 1;
    }
    if (r.status == SimulationStatus::Completed) r.message = formatted("completed %.3f s", r.steps * dt);
    return r;
  }

 private:
  const Model& model_;
  const SimulationOptions& base_;
  const int n_;
  ClosedLoop loop_;
  VecN q_home_;
  std::vector<double> static_command_;
  LoopReference reference_;
};

void checkStep(const SimulationOptions& base) {
  if (!(base.physics.step_s > 0.0))
    throw InputError("tuning: step_s must be > 0 (got " + std::to_string(base.physics.step_s) + ")");
}

ExperimentRecord runExperiment(const Model& model, const std::vector<PidGains>& gains, const Experiment& e,
                               const SimulationOptions& base, const std::atomic<bool>* cancel = nullptr) {
  checkStep(base);
  ActuatorExperiment experiment(model, gains, base);
  return experiment.run(e, cancel);
}

// ---- Step response analysis -------------------------------------------------

// First time the normalised response y/A reaches `level`, interpolated; NaN if never.
double firstCrossing(const std::vector<double>& t, const std::vector<double>& y, double amplitude, double level) {
  for (std::size_t k = 1; k < y.size(); ++k) {
    const double a = y[k - 1] / amplitude, b = y[k] / amplitude;
    if (a < level && b >= level) return t[k - 1] + (level - a) / (b - a) * (t[k] - t[k - 1]);
  }
  return kNaN;
}

void analyseStep(StepResponse& r, double settle_band) {
  const std::vector<double>& t = r.time;
  const std::vector<double>& y = r.response;
  const double a = r.amplitude;
  r.rise_time_s = firstCrossing(t, y, a, 0.9) - firstCrossing(t, y, a, 0.1);
  double peak = 0.0;
  for (double v : y) peak = std::max(peak, v / a);
  r.overshoot = std::max(0.0, peak - 1.0);
  std::size_t last_outside = y.size();
  for (std::size_t k = 0; k < y.size(); ++k)
    if (std::abs(y[k] - a) > settle_band * std::abs(a)) last_outside = k;
  if (last_outside == y.size())
    r.settling_time_s = 0.0;
  else if (last_outside + 1 >= y.size())
    r.settling_time_s = kNaN;
  else
    r.settling_time_s = t[last_outside + 1];
  const std::size_t tail = std::max<std::size_t>(1, y.size() / 10);
  double error = 0.0;
  for (std::size_t k = y.size() - tail; k < y.size(); ++k) error += a - y[k];
  r.steady_state_error = error / static_cast<double>(tail);
  r.peak_effort = 0.0;
  for (double f : r.effort) r.peak_effort = std::max(r.peak_effort, std::abs(f));
}

StepResponse stepResponseImpl(const Model& model, const std::vector<PidGains>& gains, const StepResponseOptions& o,
                              const SimulationOptions& base, const std::atomic<bool>* cancel) {
  checkActuator(model, o.actuator, "step response");
  if (!(o.duration_s > 0.0))
    throw InputError("step response: duration_s must be > 0 (got " + std::to_string(o.duration_s) + ")");
  if (!(o.settle_band > 0.0))
    throw InputError("step response: settle_band must be > 0 (got " + std::to_string(o.settle_band) + ")");
  StepResponse r;
  r.amplitude = o.amplitude != 0.0 ? o.amplitude : 0.02 * actuatorRange(model, o.actuator);
  if (!(std::abs(r.amplitude) > 0.0))
    throw InputError("step response: amplitude 0 and the actuator has no range to take 2 % of");
  Experiment e;
  e.actuator = o.actuator;
  e.duration_s = o.duration_s;
  const double amplitude = r.amplitude;
  // Rate reference 0: the derivative acts on the measurement, so the step
  // gives no derivative kick (as a servo drive would run it).
  e.command = [amplitude](double) { return CommandSample{amplitude, 0.0}; };
  ExperimentRecord rec = runExperiment(model, resolvedGains(model, gains, "step response"), e, base, cancel);
  r.status = rec.status;
  r.message = rec.message;
  r.time = std::move(rec.time);
  r.response = std::move(rec.position);
  r.effort = std::move(rec.effort);
  if (!r.time.empty()) analyseStep(r, o.settle_band);
  return r;
}

// ---- Frequency response -----------------------------------------------------

// Least-squares fit y = a sin(w t) + b cos(w t) + c over samples from `from`;
// returns the complex amplitude a + i b (phase relative to sin(w t)).
std::complex<double> firstHarmonic(const std::vector<double>& t, const std::vector<double>& y, double w,
                                   std::size_t from) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t k = from; k < y.size(); ++k) {
    const Eigen::Vector3d basis(std::sin(w * t[k]), std::cos(w * t[k]), 1.0);
    normal += basis * basis.transpose();
    rhs += basis * y[k];
  }
  const Eigen::Vector3d x = normal.ldlt().solve(rhs);
  return {x[0], x[1]};
}

std::vector<double> defaultFrequencies() {
  std::vector<double> f(12);
  for (int k = 0; k < 12; ++k) f[k] = 0.2 * std::pow(100.0, k / 11.0);
  return f;
}

// The -3 dB point, interpolated in log-frequency between the last point above
// and the first below; NaN if the gain never falls below or starts below.
double bandwidth(const std::vector<FrequencyPoint>& points) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (points[k].gain_db >= -3.0) continue;
    if (k == 0) return kNaN;
    const FrequencyPoint &a = points[k - 1], &b = points[k];
    const double s = (-3.0 - a.gain_db) / (b.gain_db - a.gain_db);
    return std::exp(std::log(a.frequency_hz) + s * (std::log(b.frequency_hz) - std::log(a.frequency_hz)));
  }
  return kNaN;
}

// ---- Relay -------------------------------------------------------------------

struct Oscillation {
  double amplitude = 0.0, period = 0.0, spread = kInf;
  int periods = 0;
};

// Amplitude (half peak-to-peak) and period (upward crossings of the mean, a
// Schmitt trigger at a quarter amplitude below it so chatter near the mean
// counts once) of y over samples from `from`.
Oscillation measureOscillation(const std::vector<double>& t, const std::vector<double>& y, std::size_t from) {
  Oscillation o;
  if (from + 2 >= y.size()) return o;
  const auto [lo, hi] = std::minmax_element(y.begin() + from, y.end());
  o.amplitude = 0.5 * (*hi - *lo);
  const double mean = std::accumulate(y.begin() + from, y.end(), 0.0) / static_cast<double>(y.size() - from);
  std::vector<double> crossings;
  bool armed = false;
  for (std::size_t k = from + 1; k < y.size(); ++k) {
    if (y[k] - mean < -0.25 * o.amplitude) armed = true;
    if (armed && y[k - 1] < mean && y[k] >= mean) {
      crossings.push_back(t[k - 1] + (mean - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]));
      armed = false;
    }
  }
  o.periods = static_cast<int>(crossings.size()) - 1;
  if (o.periods < 1) return o;
  double shortest = kInf, longest = 0.0;
  for (std::size_t k = 1; k < crossings.size(); ++k) {
    shortest = std::min(shortest, crossings[k] - crossings[k - 1]);
    longest = std::max(longest, crossings[k] - crossings[k - 1]);
  }
  o.period = (crossings.back() - crossings.front()) / o.periods;
  o.spread = (longest - shortest) / o.period;
  return o;
}

// Relay amplitude d: as given, else 10 % of the command limit at rest, else
// 10 % of the static load.
double relayAmplitude(const Model& model, const RelayOptions& o, double static_command) {
  if (o.relay_amplitude != 0.0) return std::abs(o.relay_amplitude);
  const CommandRange range = commandRange(model, o.actuator, 0.0);
  if (std::isfinite(range.max)) return 0.1 * range.max;
  if (static_command != 0.0) return 0.1 * std::abs(static_command);
  throw InputError("relay tuning: actuator " + std::to_string(o.actuator) +
                   " has no force limit and no static load to take 10 % of; give relay_amplitude");
}

// ---- Gain optimisation ----------------------------------------------------------

// The first window_s seconds of the trajectory (every sample up to the first
// at or past the window's end; at least two).
PoseTrajectory windowed(const PoseTrajectory& trajectory, double window_s) {
  if (window_s <= 0.0) return trajectory;
  PoseTrajectory w;
  w.origin = trajectory.origin;
  for (int k = 0; k < trajectory.sampleCount(); ++k) {
    w.times.push_back(trajectory.times[k]);
    w.poses.push_back(trajectory.poses[k]);
    if (k >= 1 && trajectory.times[k] - trajectory.times.front() >= window_s) break;
  }
  return w;
}

struct TrackingScore {
  bool completed = false;
  bool cancelled = false;
  double ise = 0.0;                 // sum over actuators of the integral of the squared position error
  double saturated_fraction = 0.0;  // of the recorded samples where any actuator saturated
};

TrackingScore trackingScore(const SimulationResult& run) {
  TrackingScore s;
  s.completed = run.completed();
  s.cancelled = run.status == SimulationStatus::Cancelled;
  if (!s.completed || run.samples() < 2) return s;
  int saturated_rows = 0;
  for (int k = 0; k < run.samples(); ++k) {
    const double dt = k == 0 ? 0.0 : run.time[k] - run.time[k - 1];
    s.ise += (run.commanded_position.row(k) - run.actual_position.row(k)).squaredNorm() * dt;
    if (run.saturated.row(k).maxCoeff() > 0) ++saturated_rows;
  }
  s.saturated_fraction = static_cast<double>(saturated_rows) / run.samples();
  return s;
}

// Cost of a diverged evaluation: worse than any finite cost a working set reaches.
constexpr double kFailedCost = 1e6;

class GainCost {
 public:
  GainCost(const Model& model, const PoseTrajectory& trajectory, const GainOptimisationOptions& options,
           const SimulationOptions& base, const std::atomic<bool>* cancel)
      : model_(model), trajectory_(trajectory), options_(options), base_(base), cancel_(cancel) {}

  // The cost of `gains` on every actuator; NaN if cancelled. The first call
  // sets the ISE normalisation.
  double operator()(const PidGains& gains) {
    SimulationOptions options = base_;
    options.control.gains = {gains};
    const TrackingScore score = trackingScore(simulateTrajectory(model_, trajectory_, options, {}, cancel_));
    if (score.cancelled) return kNaN;
    if (!score.completed) return kFailedCost;
    StepResponseOptions step;
    step.actuator = 0;
    step.duration_s = options_.step_duration_s;
    const StepResponse r = stepResponseImpl(model_, {gains}, step, base_, cancel_);
    if (r.status == SimulationStatus::Cancelled) return kNaN;
    if (r.status != SimulationStatus::Completed) return kFailedCost;
    if (!(ise0_ > 0.0)) ise0_ = score.ise > 0.0 ? score.ise : 1.0;
    return options_.weight_ise * score.ise / ise0_ + options_.weight_overshoot * r.overshoot +
           options_.weight_saturation * score.saturated_fraction;
  }

 private:
  const Model& model_;
  const PoseTrajectory& trajectory_;
  const GainOptimisationOptions& options_;
  const SimulationOptions& base_;
  const std::atomic<bool>* cancel_;
  double ise0_ = 0.0;
};

// Which of kp, ki, kd are optimised (in log space): kp always, ki and kd
// unless zero in the initial set.
struct LogGainMap {
  PidGains initial;
  std::vector<int> active;  // 0 = kp, 1 = ki, 2 = kd

  explicit LogGainMap(const PidGains& g) : initial(g) {
    active.push_back(0);
    if (g.ki > 0.0) active.push_back(1);
    if (g.kd > 0.0) active.push_back(2);
  }
  Eigen::VectorXd start() const {
    Eigen::VectorXd x(active.size());
    for (std::size_t k = 0; k < active.size(); ++k) x[k] = std::log(component(initial, active[k]));
    return x;
  }
  PidGains gains(const Eigen::VectorXd& x) const {
    PidGains g = initial;
    for (std::size_t k = 0; k < active.size(); ++k) component(g, active[k]) = std::exp(x[k]);
    return g;
  }
  static double& component(PidGains& g, int c) { return c == 0 ? g.kp : c == 1 ? g.ki : g.kd; }
  static double component(const PidGains& g, int c) { return c == 0 ? g.kp : c == 1 ? g.ki : g.kd; }
};

// Nelder-Mead (Lagarias et al. 1998 coefficients: reflect 1, expand 2,
// contract 1/2, shrink 1/2) with an evaluation budget; `evaluate` returns NaN
// to stop (cancelled).
class NelderMead {
 public:
  using Function = std::function<double(const Eigen::VectorXd&)>;

  NelderMead(Function f, int budget) : f_(std::move(f)), budget_(budget) {}

  // Minimises from the simplex x0, x0 + step e_k; the best point and value.
  void run(const Eigen::VectorXd& x0, double step) {
    const int n = static_cast<int>(x0.size());
    simplex_.push_back(x0);
    values_.push_back(value0_);
    for (int k = 0; k < n && !stop_; ++k) add(x0 + step * Eigen::VectorXd::Unit(n, k));
    while (!stop_ && evaluations_ < budget_) iterate();
  }

  // The first evaluation, made by the caller (the initial gains).
  void setStartValue(double v) { value0_ = v; }
  bool stopped() const { return stop_; }

 private:
  bool evaluate(const Eigen::VectorXd& x, double& value) {
    if (evaluations_ >= budget_ || stop_) return false;
    value = f_(x);
    ++evaluations_;
    if (std::isnan(value)) stop_ = true;
    return !stop_;
  }
  void add(const Eigen::VectorXd& x) {
    double v;
    if (!evaluate(x, v)) return;
    simplex_.push_back(x);
    values_.push_back(v);
  }
  void sort() {
    std::vector<std::size_t> order(simplex_.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values_[a] < values_[b]; });
    std::vector<Eigen::VectorXd> s;
    std::vector<double> v;
    for (std::size_t k : order) {
      s.push_back(simplex_[k]);
      v.push_back(values_[k]);
    }
    simplex_.swap(s);
    values_.swap(v);
  }
  void iterate() {
    sort();
    const std::size_t worst = simplex_.size() - 1;
    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(simplex_[0].size());
    for (std::size_t k = 0; k < worst; ++k) centroid += simplex_[k];
    centroid /= static_cast<double>(worst);
    const Eigen::VectorXd reflected = centroid + (centroid - simplex_[worst]);
    double fr;
    if (!evaluate(reflected, fr)) return;
    if (fr < values_[0]) {
      double fe;
      const Eigen::VectorXd expanded = centroid + 2.0 * (centroid - simplex_[worst]);
      if (evaluate(expanded, fe) && fe < fr) return replaceWorst(expanded, fe);
      return replaceWorst(reflected, fr);
    }
    if (fr < values_[worst - 1]) return replaceWorst(reflected, fr);
    const bool outside = fr < values_[worst];
    const Eigen::VectorXd contracted =
        outside ? centroid + 0.5 * (reflected - centroid) : centroid + 0.5 * (simplex_[worst] - centroid);
    double fc;
    if (!evaluate(contracted, fc)) return;
    if (fc < (outside ? fr : values_[worst])) return replaceWorst(contracted, fc);
    for (std::size_t k = 1; k < simplex_.size(); ++k) {
      simplex_[k] = simplex_[0] + 0.5 * (simplex_[k] - simplex_[0]);
      if (!evaluate(simplex_[k], values_[k])) return;
    }
  }
  void replaceWorst(const Eigen::VectorXd& x, double v) {
    simplex_.back() = x;
    values_.back() = v;
  }

  Function f_;
  int budget_;
  int evaluations_ = 1;  // the start value counts
  double value0_ = kNaN;
  bool stop_ = false;
  std::vector<Eigen::VectorXd> simplex_;
  std::vector<double> values_;
};

}  // namespace

StepResponse stepResponse(const Model& model, const std::vector<PidGains>& gains, const StepResponseOptions& options,
                          const SimulationOptions& base) {
  return stepResponseImpl(model, gains, options, base, nullptr);
}

FrequencyResponse frequencyResponse(const Model& model, const std::vector<PidGains>& gains,
                                    const FrequencyResponseOptions& options, const SimulationOptions& base) {
  checkActuator(model, options.actuator, "frequency response");
  if (options.cycles < 1)
    throw InputError("frequency response: cycles must be >= 1 (got " + std::to_string(options.cycles) + ")");
  std::vector<double> frequencies = options.frequencies_hz.empty() ? defaultFrequencies() : options.frequencies_hz;
  for (double f : frequencies)
    if (!(f > 0.0)) throw InputError("frequency response: frequencies must be > 0 Hz (got " + std::to_string(f) + ")");
  std::sort(frequencies.begin(), frequencies.end());
  const double amplitude =
      options.amplitude != 0.0 ? options.amplitude : 0.005 * actuatorRange(model, options.actuator);
  if (!(std::abs(amplitude) > 0.0)) throw InputError("frequency response: amplitude 0 and the actuator has no range");
  const std::vector<PidGains> all = resolvedGains(model, gains, "frequency response");
  constexpr int kSettleCycles = 2;
  FrequencyResponse response;
  double previous_phase = 0.0;
  for (double f : frequencies) {
    const double w = 2.0 * std::numbers::pi * f;
    Experiment e;
    e.actuator = options.actuator;
    e.duration_s = (kSettleCycles + options.cycles) / f;
    e.command = [amplitude, w](double t) { return CommandSample{amplitude * std::sin(w * t), 0.0}; };
    const ExperimentRecord rec = runExperiment(model, all, e, base);
    if (rec.status != SimulationStatus::Completed) {
      response.status = rec.status;
      response.message = formatted("at %.4g Hz: ", f) + rec.message;
      break;
    }
    const std::size_t from = static_cast<std::size_t>(std::lround(kSettleCycles / f / base.physics.step_s));
    const std::complex<double> ratio =
        firstHarmonic(rec.time, rec.position, w, from) / firstHarmonic(rec.time, rec.command, w, from);
    FrequencyPoint p;
    p.frequency_hz = f;
    p.gain = std::abs(ratio);
    p.gain_db = 20.0 * std::log10(p.gain);
    // Unwrapped across frequencies: the lag keeps growing past -180 deg.
    double phase = std::arg(ratio) * 180.0 / std::numbers::pi;
    while (phase - previous_phase > 180.0) phase -= 360.0;
    while (phase - previous_phase < -180.0) phase += 360.0;
    p.phase_deg = previous_phase = phase;
    response.points.push_back(p);
  }
  response.bandwidth_hz = bandwidth(response.points);
  if (response.status == SimulationStatus::Completed)
    response.message = formatted("%.0f frequencies, bandwidth %.4g Hz", static_cast<double>(response.points.size()),
                                 response.bandwidth_hz);
  return response;
}

RelayTuning relayTune(const Model& model, const std::vector<PidGains>& hold_gains, const RelayOptions& options,
                      const SimulationOptions& base) {
  checkActuator(model, options.actuator, "relay tuning");
  if (!(options.duration_s > 0.0))
    throw InputError("relay tuning: duration_s must be > 0 (got " + std::to_string(options.duration_s) + ")");
  if (options.hysteresis < 0.0)
    throw InputError("relay tuning: hysteresis must be >= 0 (got " + std::to_string(options.hysteresis) + ")");
  checkStep(base);
  const std::vector<PidGains> gains = resolvedGains(model, hold_gains, "relay tuning");
  ActuatorExperiment loop(model, gains, base);
  Experiment e;
  e.actuator = options.actuator;
  e.duration_s = options.duration_s;
  e.relay = true;
  e.relay_amplitude = relayAmplitude(model, options, loop.staticCommand(options.actuator));
  e.hysteresis = options.hysteresis;
  e.command = [](double) { return CommandSample{}; };
  const ExperimentRecord rec = loop.run(e, nullptr);
  RelayTuning r;
  r.status = rec.status;
  r.message = rec.message;
  if (rec.status != SimulationStatus::Completed) return r;
  const Oscillation o = measureOscillation(rec.time, rec.position, rec.time.size() / 2);
  r.oscillation_amplitude = o.amplitude;
  r.ultimate_period_s = o.period;
  if (!(o.amplitude > 0.0) || o.periods < 1) {
    r.message = "relay tuning: no oscillation in the measured half";
    return r;
  }
  r.ultimate_gain = 4.0 * e.relay_amplitude / (std::numbers::pi * o.amplitude);
  r.gains = gainsOf(gains, options.actuator);  // keeps its derivative filter and anti-windup
  r.gains.kp = 0.6 * r.ultimate_gain;
  r.gains.ki = r.gains.kp / (0.5 * o.period);
  r.gains.kd = r.gains.kp * o.period / 8.0;
  r.converged = o.periods >= 3 && o.spread < 0.1;
  r.message = formatted("relay d = %.4g: amplitude %.4g, Tu %.4g s", e.relay_amplitude, o.amplitude, o.period) +
              formatted(", %.0f periods, spread %.3g", o.periods, o.spread) +
              (r.converged ? "" : " (not converged: needs 3 periods within 10 %)");
  return r;
}

AutoTuning autoTune(const Model& model, const std::vector<PidGains>& hold_gains, const RelayOptions& options,
                    const SimulationOptions& base) {
  checkActuator(model, options.actuator, "auto-tuning");
  AutoTuning tuning;
  tuning.used = options;
  const ActuatorLimits& limits = model.actuator_limits[options.actuator];
  if (tuning.used.hysteresis == 0.0) tuning.used.hysteresis = 0.005 * (limits.max - limits.min);
  tuning.result = relayTune(model, hold_gains, tuning.used, base);
  const double limit = limits.max_force;
  if (tuning.result.converged || options.relay_amplitude != 0.0 || !(limit > 0.0 && std::isfinite(limit)))
    return tuning;
  RelayOptions retry = tuning.used;
  retry.relay_amplitude = 0.5 * limit;
  retry.duration_s = std::max(options.duration_s, 8.0);
  RelayTuning second = relayTune(model, hold_gains, retry, base);
  if (!second.converged) return tuning;
  tuning.note = "the 10 % relay did not converge (" + tuning.result.message +
                "); retried at 50 % of the force limit over " + formatted("%.0f", retry.duration_s) + " s";
  tuning.result = std::move(second);
  tuning.used = retry;
  return tuning;
}

GainOptimisation optimiseGains(const Model& model, const PoseTrajectory& trajectory, const PidGains& initial,
                               const GainOptimisationOptions& options, const SimulationOptions& base,
                               const TuningProgress& progress, const std::atomic<bool>* cancel) {
  if (!(initial.kp > 0.0) || initial.ki < 0.0 || initial.kd < 0.0)
    throw InputError(formatted("gain optimisation: initial gains need kp > 0, ki >= 0, kd >= 0 (got %g, %g, %g)",
                               initial.kp, initial.ki, initial.kd));
  if (options.max_evaluations < 1)
    throw InputError("gain optimisation: max_evaluations must be >= 1 (got " + std::to_string(options.max_evaluations) +
                     ")");
  GainOptimisation result;
  result.initial = result.best = initial;
  result.initial_cost = result.best_cost = kNaN;
  if (cancel && cancel->load()) {
    result.message = "cancelled before the first evaluation";
    return result;
  }
  const PoseTrajectory window = windowed(trajectory, options.window_s);
  GainCost cost(model, window, options, base, cancel);
  const LogGainMap map(initial);
  auto record = [&](const PidGains& g, double c) {
    ++result.evaluations;
    if (c < result.best_cost || std::isnan(result.best_cost)) {
      result.best_cost = c;
      result.best = g;
    }
    result.cost_history.push_back(result.best_cost);
    if (progress) progress(static_cast<double>(result.evaluations) / options.max_evaluations);
  };
  const double c0 = cost(initial);
  if (std::isnan(c0)) {
    result.message = "cancelled during the first evaluation";
    return result;
  }
  result.initial_cost = c0;
  record(initial, c0);
  NelderMead search(
      [&](const Eigen::VectorXd& x) {
        const PidGains g = map.gains(x);
        const double c = cost(g);
        if (!std::isnan(c)) record(g, c);
        return c;
      },
      options.max_evaluations);
  search.setStartValue(c0);
  search.run(map.start(), std::log(2.0));  // first simplex: each gain doubled
  result.message =
      formatted("%.0f evaluations, cost %.4g -> %.4g", result.evaluations, result.initial_cost, result.best_cost) +
      (search.stopped() ? " (cancelled)" : "");
  return result;
}

}  // namespace stewart
