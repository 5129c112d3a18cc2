#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/jobs/report.hpp"
#include "engine/jobs/simulation_jobs.hpp"
#include "engine/simulation/tracking_metrics.hpp"
#include "engine/trajectory/trajectory_build.hpp"
#include "engine/tuning/tuning.hpp"

namespace stewart {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct Evaluated {
  std::string name;
  PidGains gains;
  StepResponse step;
  FrequencyResponse frequency;
  double ise = 0.0;            // summed over actuators, unit^2 s
  double max_rms_error = 0.0;  // worst actuator, m or rad
  double max_error = 0.0;
  double saturated_fraction = 0.0;
  std::string status = "completed";
};

PoseTrajectory window(const PoseTrajectory& t, double seconds) {
  if (seconds <= 0.0 || t.duration() <= seconds) return t;
  PoseTrajectory w;
  w.origin = t.origin;
  for (int k = 0; k < t.sampleCount() && t.times[k] <= t.times.front() + seconds; ++k) {
    w.times.push_back(t.times[k]);
    w.poses.push_back(t.poses[k]);
  }
  return w;
}

Evaluated evaluate(const Model& model, const std::string& name, const PidGains& gains, const PoseTrajectory& trajectory,
                   const TuneJobSpec& spec) {
  Evaluated e{name, gains, {}, {}};
  const std::vector<PidGains> all(1, gains);
  StepResponseOptions step;
  step.actuator = spec.actuator;
  e.step = stepResponse(model, all, step, spec.options);
  FrequencyResponseOptions frequency;
  frequency.actuator = spec.actuator;
  e.frequency = frequencyResponse(model, all, frequency, spec.options);
  SimulationOptions options = spec.options;
  options.control.gains = all;
  const SimulationResult run = simulateTrajectory(model, trajectory, options);
  const TrackingMetrics m = trackingMetrics(model, run);
  for (int i = 0; i < model.legCount(); ++i) {
    e.ise += m.position_error[i].ise;
    e.max_rms_error = std::max(e.max_rms_error, m.position_error[i].rms);
    e.max_error = std::max(e.max_error, m.position_error[i].max_abs);
    e.saturated_fraction = std::max(e.saturated_fraction, m.saturated_fraction[i]);
  }
  if (!run.completed()) e.status = std::string(simulationStatusName(run.status)) + ": " + run.message;
  return e;
}

nlohmann::json nullable(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json toJson(const Model& model, const Evaluated& e) {
  const double scale = model.isRotary() ? kRadToDeg : 1000.0;
  return {{"name", e.name},
          {"kp", e.gains.kp},
          {"ki", e.gains.ki},
          {"kd", e.gains.kd},
          {"step_rise_time_s", nullable(e.step.rise_time_s)},
          {"step_overshoot_percent", nullable(100.0 * e.step.overshoot)},
          {"step_settling_time_s", nullable(e.step.settling_time_s)},
          {"bandwidth_hz", nullable(e.frequency.bandwidth_hz)},
          {"trajectory_ise", nullable(e.ise)},
          {model.isRotary() ? "trajectory_max_rms_error_deg" : "trajectory_max_rms_error_mm",
           nullable(e.max_rms_error * scale)},
          {model.isRotary() ? "trajectory_max_error_deg" : "trajectory_max_error_mm", nullable(e.max_error * scale)},
          {"saturated_fraction", e.saturated_fraction},
          {"status", e.status}};
}

// The columns of <job>_gains.csv, in the order of toJson's keys as written
// there (nlohmann::json sorts keys, so the order is kept here).
std::vector<std::string> gainColumns(const Model& model) {
  const std::string unit = model.isRotary() ? "deg" : "mm";
  return {"name",
          "kp",
          "ki",
          "kd",
          "step_rise_time_s",
          "step_overshoot_percent",
          "step_settling_time_s",
          "bandwidth_hz",
          "trajectory_ise",
          "trajectory_max_rms_error_" + unit,
          "trajectory_max_error_" + unit,
          "saturated_fraction",
          "status"};
}

std::string gainsCsv(const Model& model, const nlohmann::json& rows) {
  const std::vector<std::string> columns = gainColumns(model);
  std::ostringstream out;
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << '\n';
  for (const nlohmann::json& row : rows) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const nlohmann::json& value = row[columns[c]];
      if (c) out << ',';
      if (value.is_string()) out << csvCell(value.get<std::string>());
      if (value.is_number()) out << formatShortest(value.get<double>());  // null: an empty cell
    }
    out << '\n';
  }
  return out.str();
}

std::vector<Figure> tuningFigures(const Model& model, const std::vector<Evaluated>& sets, const GainOptimisation* opt,
                                  const std::string& stem, int actuator) {
  const double scale = model.isRotary() ? kRadToDeg : 1000.0;
  const std::string unit = model.isRotary() ? "deg" : "mm";
  const std::string which = " (actuator " + std::to_string(actuator + 1) + ")";
  Chart step;
  step.title = "Step response" + which;
  step.y_label = "position from home";
  step.y_unit = unit;
  Chart bode;
  bode.title = "Closed-loop gain" + which;
  bode.x_label = "frequency";
  bode.x_unit = "Hz";
  bode.y_label = "gain";
  bode.y_unit = "dB";
  bode.limits.push_back({"-3 dB", -3.0});
  for (std::size_t s = 0; s < sets.size(); ++s) {
    ChartSeries r{sets[s].name, sets[s].step.time, {}, seriesColour(static_cast<int>(s))};
    for (double v : sets[s].step.response) r.y.push_back(v * scale);
    step.series.push_back(std::move(r));
    ChartSeries g{sets[s].name, {}, {}, seriesColour(static_cast<int>(s))};
    for (const FrequencyPoint& p : sets[s].frequency.points) {
      g.x.push_back(p.frequency_hz);
      g.y.push_back(p.gain_db);
    }
    bode.series.push_back(std::move(g));
  }
  std::vector<Figure> figures{{stem + "_step_response.png", step}, {stem + "_frequency_response.png", bode}};
  if (opt && !opt->cost_history.empty()) {
    Chart cost;
    cost.title = "Gain optimisation";
    cost.x_label = "evaluation";
    cost.x_unit = "";
    cost.y_label = "best cost";
    cost.y_unit = "";
    ChartSeries c{"best cost", {}, opt->cost_history, seriesColour(0)};
    for (std::size_t k = 0; k < opt->cost_history.size(); ++k) c.x.push_back(static_cast<double>(k + 1));
    cost.series.push_back(std::move(c));
    figures.push_back({stem + "_optimisation.png", cost});
  }
  return figures;
}

}  // namespace

void runTuneJob(const JobContext& context, const TuneJobSpec& spec, JobOutcome& outcome) {
  const Model& model = context.project.model;
  const TrajectorySpec* to_run = context.trajectoryToRun(spec.trajectory, outcome);
  if (!to_run) return;
  const TrajectorySpec& trajectory_spec = *to_run;
  const std::string stem = fileStemForJob(context.job.name);
  const std::filesystem::path csv = context.outputFile(stem + "_gains.csv");
  context.report(0.0);
  const PoseTrajectory trajectory = window(buildTrajectory(model, trajectory_spec).trajectory, spec.window);
  const PidGains initial =
      spec.options.control.gains.empty() ? defaultGains(model)[spec.actuator] : spec.options.control.gains.front();

  std::vector<std::pair<std::string, PidGains>> sets{{"initial", initial}};
  for (const TuneJobSpec::GainSet& c : spec.compare) sets.push_back({c.name, c.gains});
  if (spec.relay) {
    RelayOptions relay;
    relay.actuator = spec.actuator;  // hysteresis, amplitude and retry: autoTune's policy, as in the GUI
    const AutoTuning tuning = autoTune(model, std::vector<PidGains>(1, initial), relay, spec.options);
    const RelayTuning& r = tuning.result;
    if (!tuning.note.empty()) outcome.message += "relay: " + tuning.note + "; ";
    outcome.metrics["relay_converged"] = r.converged;
    outcome.metrics["relay_ultimate_gain"] = nullable(r.ultimate_gain);
    outcome.metrics["relay_ultimate_period_s"] = nullable(r.ultimate_period_s);
    outcome.units["relay_ultimate_period_s"] = "s";
    if (r.converged)
      sets.push_back({"ziegler_nichols", r.gains});
    else
      outcome.message += "relay: " + r.message + "; ";
  }
  context.report(0.2);
  GainOptimisation optimised;
  if (spec.optimise) {
    GainOptimisationOptions o;
    o.max_evaluations = spec.max_evaluations;
    optimised =
        optimiseGains(model, trajectory, initial, o, spec.options, [&](double f) { context.report(0.2 + 0.6 * f); });
    sets.push_back({"optimised", optimised.best});
    outcome.metrics["optimisation_evaluations"] = optimised.evaluations;
    outcome.metrics["optimisation_initial_cost"] = optimised.initial_cost;
    outcome.metrics["optimisation_best_cost"] = optimised.best_cost;
  }
  std::vector<Evaluated> evaluated;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    evaluated.push_back(evaluate(model, sets[s].first, sets[s].second, trajectory, spec));
    context.report(0.8 + 0.2 * (s + 1) / sets.size());
  }
  outcome.tables = nlohmann::json::array();
  for (const Evaluated& e : evaluated) {
    outcome.tables.push_back(toJson(model, e));
    for (const char* g : {"kp", "ki", "kd"}) outcome.metrics[e.name + "_" + g] = outcome.tables.back()[g];
    outcome.metrics[e.name + "_trajectory_ise"] = outcome.tables.back()["trajectory_ise"];
  }
  writeTextFileAtomically(gainsCsv(model, outcome.tables), csv);
  outcome.files.push_back(csv.filename().string());
  outcome.figures = tuningFigures(model, evaluated, spec.optimise ? &optimised : nullptr, stem, spec.actuator);
  for (const Figure& figure : outcome.figures) context.outputFile(figure.file);
  std::ostringstream m;
  m.precision(3);
  for (const Evaluated& e : evaluated)
    m << e.name << " (" << e.gains.kp << "/" << e.gains.ki << "/" << e.gains.kd << "): ISE " << e.ise << "; ";
  outcome.message += m.str();
  context.report(1.0);
}

}  // namespace stewart
