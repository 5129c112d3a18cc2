#include "engine/jobs/simulation_jobs.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "engine/jobs/report.hpp"
#include "engine/jobs/simulation_report.hpp"
#include "engine/plot/simulation_charts.hpp"
#include "engine/simulation/tracking_metrics.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart {
namespace {

constexpr double kRadPerSecToRpm = 60.0 / (2.0 * std::numbers::pi);

// The run's status as the job's: a diverged or cancelled simulation fails the job.
void takeStatus(const SimulationResult& run, JobOutcome& outcome) {
  if (!run.completed()) outcome.status = "failed";
}

void compareWithReference(const TrackingMetrics& m, const std::array<double, 3>& reference, JobOutcome& outcome) {
  static const char* const kNames[3] = {"x", "y", "z"};
  std::ostringstream s;
  s.precision(3);
  s << " (reference";
  for (int c = 0; c < 3; ++c) {
    outcome.metrics[std::string("reference_r2_") + kNames[c]] = reference[c];
    const double r2 = m.pose_r_squared[c];
    outcome.metrics[std::string("r2_above_reference_") + kNames[c]] =
        std::isfinite(r2) ? nlohmann::json(r2 > reference[c]) : nlohmann::json(nullptr);
    s << ' ' << kNames[c] << ' ' << reference[c];
  }
  s << ')';
  outcome.message += s.str();
}

// The same run on the ideal plant (the controller's model itself), its
// figures under "ideal_plant" and in the message: what the mismatch costs.
void compareWithIdealPlant(const Model& model, const PoseTrajectory& trajectory, const SimulateJobSpec& spec,
                           const JobContext& context, JobOutcome& outcome) {
  const SimulationOptions ideal = onIdealPlant(spec.options);
  const SimulationResult run =
      simulateTrajectory(model, trajectory, ideal, [&](double f) { context.report(0.47 + 0.45 * f); });
  const TrackingMetrics metrics = trackingMetrics(model, run, spec.metrics_from);
  nlohmann::json figures, units;
  simulationMetrics(model, run, metrics, figures, units);
  // Flat like every metric: the tracking keys, prefixed.
  for (const auto& [key, value] : figures.items()) {
    const bool tracking = key.starts_with("rms_error_") || key.starts_with("max_error_") || key.starts_with("r2_") ||
                          key.starts_with("max_rms_error_") || key == "simulation_status";
    if (!tracking) continue;
    outcome.metrics["ideal_plant_" + key] = value;
    if (units.contains(key)) outcome.units["ideal_plant_" + key] = units[key];
  }
  outcome.message += "; ideal plant: " + simulationSummary(model, run, metrics);
}

}  // namespace

void runSimulateJob(const JobContext& context, const SimulateJobSpec& spec, JobOutcome& outcome) {
  const TrajectorySpec* to_run = context.trajectoryToRun(spec.trajectory, outcome);
  if (!to_run) return;
  const TrajectorySpec& trajectory = *to_run;
  const std::string stem = fileStemForJob(context.job.name);
  const std::filesystem::path csv = context.outputFile(stem + "_simulation.csv");
  Model model = context.project.model;
  if (spec.payload) model.payload = *spec.payload;
  context.report(0.0);
  const BuiltTrajectory built = buildTrajectory(model, trajectory);
  const bool comparing = !spec.options.plant.ideal() && spec.compare_ideal;
  const double share = comparing ? 0.45 : 0.9;
  const SimulationResult run =
      simulateTrajectory(model, built.trajectory, spec.options, [&](double f) { context.report(0.02 + share * f); });
  const TrackingMetrics metrics = trackingMetrics(model, run, spec.metrics_from);
  writeSimulationCsv(model, run, spec.csv_rate_hz, csv);
  outcome.files.push_back(csv.filename().string());
  simulationMetrics(model, run, metrics, outcome.metrics, outcome.units);
  outcome.message = simulationSummary(model, run, metrics);
  if (!spec.options.plant.ideal()) {
    outcome.metrics["plant"] = plantSummary(model, spec.options.plant);
    outcome.message += " (plant: " + plantSummary(model, spec.options.plant) + ")";
    if (spec.compare_ideal) compareWithIdealPlant(model, built.trajectory, spec, context, outcome);
  }
  if (spec.reference_r_squared) compareWithReference(metrics, *spec.reference_r_squared, outcome);
  outcome.figures = simulationFigures(model, run, trajectory.name, stem);
  for (const Figure& figure : outcome.figures) context.outputFile(figure.file);
  takeStatus(run, outcome);
  context.report(1.0);
}

namespace {

struct StudyEntry {
  int test, speed_index;
  double speed;
  bool loaded;
  std::string trajectory;
  SimulationResult result;
  TrackingMetrics metrics;
  // The three indices of the paper, summed over the three drives.
  double ise_rpm2_s = 0.0, moe_torque_N2_m2_s = 0.0, moe_power_kW2_s = 0.0;
};

void computeIndices(const Model& model, StudyEntry& e) {
  for (int i = 0; i < model.legCount(); ++i) {
    e.ise_rpm2_s += e.metrics.motor_speed_error[i].ise * kRadPerSecToRpm * kRadPerSecToRpm;
    e.moe_torque_N2_m2_s += e.metrics.moe_motor_torque[i];
    e.moe_power_kW2_s += e.metrics.moe_power[i] * 1e-6;
  }
}

// Tables 2-7 of paper 002: one per test (table = test + 1), rows ISE, MOE
// torque, MOE power, columns V1..V3 (null where a speed was not run).
nlohmann::json studyTables(const std::vector<StudyEntry>& entries) {
  std::map<int, nlohmann::json> tables;
  for (const StudyEntry& e : entries) {
    nlohmann::json& t = tables[e.test];
    if (t.is_null()) {
      t = {{"table", e.test + 1},
           {"test", e.test},
           {"loaded", e.loaded},
           {"columns", {"V1", "V2", "V3"}},
           {"speed_m_per_s", {nullptr, nullptr, nullptr}},
           {"rows",
            {{{"index", "ISE"},
              {"quantity", "motor speed error"},
              {"unit", "rpm^2 s"},
              {"values", {nullptr, nullptr, nullptr}}},
             {{"index", "MOE"},
              {"quantity", "motor torque"},
              {"unit", "N^2 m^2 s"},
              {"values", {nullptr, nullptr, nullptr}}},
             {{"index", "MOE"},
              {"quantity", "motor power"},
              {"unit", "kW^2 s"},
              {"values", {nullptr, nullptr, nullptr}}}}}};
    }
    const int c = e.speed_index - 1;
    t["speed_m_per_s"][c] = e.speed;
    t["rows"][0]["values"][c] = e.ise_rpm2_s;
    t["rows"][1]["values"][c] = e.moe_torque_N2_m2_s;
    t["rows"][2]["values"][c] = e.moe_power_kW2_s;
  }
  nlohmann::json list = nlohmann::json::array();
  for (auto& [test, table] : tables) list.push_back(std::move(table));
  return list;
}

std::string studyTablesCsv(const nlohmann::json& tables) {
  std::ostringstream out;
  out << "table,test,index,quantity,unit,V1,V2,V3\n";
  for (const nlohmann::json& t : tables)
    for (const nlohmann::json& r : t["rows"]) {
      out << t["table"].get<int>() << ',' << t["test"].get<int>() << ',' << r["index"].get<std::string>() << ','
          << csvCell(r["quantity"].get<std::string>()) << ',' << csvCell(r["unit"].get<std::string>());
      for (const nlohmann::json& v : r["values"]) out << ',' << (v.is_null() ? "" : formatShortest(v.get<double>()));
      out << '\n';
    }
  return out.str();
}

}  // namespace

void runLiftStudyJob(const JobContext& context, const LiftStudyJobSpec& spec, JobOutcome& outcome) {
  const std::string stem = fileStemForJob(context.job.name);
  const std::filesystem::path tables_csv = context.outputFile(stem + "_tables.csv");
  std::vector<StudyEntry> entries;
  int failed = 0;
  double simulated_s = 0.0, wall_s = 0.0;
  for (std::size_t r = 0; r < spec.trajectories.size(); ++r) {
    const TrajectorySpec& trajectory = findTrajectory(context.project, spec.trajectories[r]);
    const auto& source = std::get<LiftProfileSourceSpec>(trajectory.source);
    Model model = context.project.model;
    if (source.loaded) model.payload = spec.test_payload;
    const BuiltTrajectory built = buildTrajectory(model, trajectory);
    StudyEntry e{source.paper002_test,
                 source.paper002_speed_index,
                 source.paper002_speed,
                 source.loaded,
                 trajectory.name,
                 {},
                 {}};
    const double base = static_cast<double>(r) / spec.trajectories.size();
    e.result = simulateTrajectory(model, built.trajectory, spec.options,
                                  [&](double f) { context.report(base + f / spec.trajectories.size()); });
    e.metrics = trackingMetrics(model, e.result);
    computeIndices(model, e);
    const std::string run_csv = stem + "_" + fileStemForJob(trajectory.name) + ".csv";
    writeSimulationCsv(model, e.result, spec.csv_rate_hz, context.outputFile(run_csv));
    outcome.files.push_back(run_csv);
    if (!e.result.completed()) {
      ++failed;
      outcome.message += (outcome.message.empty() ? "" : "; ") + trajectory.name + ": " + e.result.message;
    }
    simulated_s += e.result.stop_time_s;
    wall_s += e.result.wall_time_s;
    entries.push_back(std::move(e));
  }
  outcome.tables = studyTables(entries);
  writeTextFileAtomically(studyTablesCsv(outcome.tables), tables_csv);
  outcome.files.insert(outcome.files.begin(), tables_csv.filename().string());
  for (const StudyEntry& e : entries) {
    const std::string key = "table" + std::to_string(e.test + 1) + "_V" + std::to_string(e.speed_index);
    outcome.metrics[key + "_ise_rpm2_s"] = e.ise_rpm2_s;
    outcome.metrics[key + "_moe_torque_N2_m2_s"] = e.moe_torque_N2_m2_s;
    outcome.metrics[key + "_moe_power_kW2_s"] = e.moe_power_kW2_s;
    outcome.units[key + "_ise_rpm2_s"] = "rpm^2 s";
    outcome.units[key + "_moe_torque_N2_m2_s"] = "N^2 m^2 s";
    outcome.units[key + "_moe_power_kW2_s"] = "kW^2 s";
  }
  outcome.metrics["runs"] = entries.size();
  outcome.metrics["failed_runs"] = failed;
  outcome.metrics["simulated_time_s"] = simulated_s;
  outcome.units["simulated_time_s"] = "s";
  std::vector<LiftStudyRun> runs;
  for (const StudyEntry& e : entries) runs.push_back({e.test, e.speed_index, e.speed, &e.result});
  outcome.figures = liftStudyFigures(runs, stem);
  for (const Figure& figure : outcome.figures) context.outputFile(figure.file);
  std::ostringstream summary;
  summary.precision(3);
  summary << entries.size() << " runs (" << simulated_s << " s simulated in " << wall_s << " s)";
  if (failed > 0) {
    outcome.status = "failed";
    outcome.message = summary.str() + ", " + std::to_string(failed) + " failed: " + outcome.message;
  } else {
    outcome.message = summary.str() + "; Tables 2-7 in " + tables_csv.filename().string();
  }
  context.report(1.0);
}

}  // namespace stewart
