#include "engine/jobs/optimize_job.hpp"

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "engine/jobs/optimize_report.hpp"
#include "engine/jobs/worst_case_simulation.hpp"
#include "engine/plot/optimization_charts.hpp"

namespace stewart {
namespace {

// "; motor <name>: pass" or "; motor <name>: fail (negative: ...)", or "" without a motor.
std::string motorVerdict(const std::vector<SignDuty>& duties) {
  std::string text;
  for (const SignDuty& d : duties)
    if (d.duty.rated && (text.empty() || !d.duty.pass))
      text = "; motor " + d.duty.motor + ": " +
             (d.duty.pass ? std::string("pass") : std::string(signWord(d.sign)) + " " + d.duty.verdict);
  return text;
}

// "; simulated: ..." for the job's message: the sign whose delivered peak
// is furthest from the inverse dynamics', and whether actuators saturated.
std::string simulationVerdict(const std::vector<std::pair<int, WorstCaseSimulation>>& runs) {
  const std::pair<int, WorstCaseSimulation>* worst = nullptr;
  for (const auto& run : runs)
    if (!worst || !(std::abs(run.second.peak_difference) <= std::abs(worst->second.peak_difference))) worst = &run;
  if (!worst) return "";
  const WorstCaseSimulation& sim = worst->second;
  if (!sim.completed()) return "; simulated " + std::string(signWord(worst->first)) + ": " + sim.simulation.message;
  std::ostringstream text;
  text.precision(4);
  text << "; simulated with all motors: " << signWord(worst->first) << " peak " << sim.delivered_peak << " N m ("
       << std::showpos << std::fixed << std::setprecision(1) << 100.0 * sim.peak_difference << std::noshowpos
       << " % of the inverse dynamics)";
  if (sim.saturated_samples > 0)
    text << ", actuators at their limit in " << sim.saturated_samples << " of " << sim.simulation.samples() << " steps";
  return text.str();
}

// Each sign's best motion followed in the Bullet simulation with all eight
// motors: the delivered axis torque beside the inverse dynamics'. Returns
// the verdict for the job's message.
std::string simulateBestMotions(const Model& model, const MotorInputs& inputs, const OptimizeJobSpec& spec,
                                const WorstCaseResult& result, JobOutcome& outcome) {
  nlohmann::json table = nlohmann::json::array();
  std::vector<std::pair<int, WorstCaseSimulation>> runs;
  for (const WorstCaseSign& sign : result.signs) {
    if (sign.best_run < 0) continue;
    const WorstCaseSimulation sim = simulateWorstCaseMotion(
        model, inputs, spec.resolved, result.runs[sign.best_run].control, sign.sign, spec.options.gravity);
    const std::string s = std::string(signWord(sign.sign)) + "_simulated_";
    auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    outcome.metrics[s + "status"] = simulationStatusName(sim.simulation.status);
    outcome.metrics[s + "peak_N_m"] = number(sim.delivered_peak);
    outcome.units[s + "peak_N_m"] = "N m";
    outcome.metrics[s + "peak_difference"] = number(sim.peak_difference);
    outcome.metrics[s + "rms_difference"] = number(sim.rms_difference);
    outcome.metrics[s + "largest_difference"] = number(sim.largest_difference);
    outcome.metrics[s + "saturated_samples"] = sim.saturated_samples;
    outcome.metrics[s + "max_axis_error_rad"] = number(sim.max_axis_error_rad);
    outcome.units[s + "max_axis_error_rad"] = "rad";
    table.push_back({{"sign", signWord(sign.sign)},
                     {"status", simulationStatusName(sim.simulation.status)},
                     {"message", sim.simulation.message},
                     {"delivered_peak_N_m", number(sim.delivered_peak)},
                     {"delivered_peak_time_s", number(sim.delivered_peak_time)},
                     {"inverse_dynamics_peak_N_m", number(sim.id_peak)},
                     {"inverse_dynamics_peak_time_s", number(sim.id_peak_time)},
                     {"peak_difference", number(sim.peak_difference)},
                     {"rms_difference", number(sim.rms_difference)},
                     {"largest_difference", number(sim.largest_difference)},
                     {"largest_difference_time_s", number(sim.largest_difference_time)},
                     {"max_axis_error_rad", number(sim.max_axis_error_rad)},
                     {"max_leg_error", number(sim.max_leg_error)},
                     {"max_leg_error_time_s", number(sim.max_leg_error_time)},
                     {"saturated_samples", sim.saturated_samples},
                     {"max_leg_command", number(sim.max_leg_command)},
                     {"max_leg_command_time_s", number(sim.max_leg_command_time)},
                     {"max_loop_drift_m", sim.simulation.max_loop_drift_m}});
    runs.emplace_back(sign.sign, sim);
  }
  outcome.tables["simulation"] = table;
  return simulationVerdict(runs);
}

}  // namespace

void runOptimizeJob(const JobContext& context, const OptimizeJobSpec& spec, JobOutcome& outcome) {
  const Model& model = context.project.model;
  const std::string stem = fileStemForJob(context.job.name);
  const bool load_case = spec.resolved.kind == WorstCaseObjective::Kind::Load;
  // Every output path is checked before the solve, which may take minutes.
  std::map<int, std::filesystem::path> trajectory_csv;
  for (int sign : spec.options.signs)
    trajectory_csv[sign] = context.outputFile(stem + "_" + signWord(sign) + "_trajectory.csv");
  const std::filesystem::path runs_csv = context.outputFile(stem + "_runs.csv");
  const std::filesystem::path history_csv = context.outputFile(stem + "_history.csv");
  const std::filesystem::path load_json = load_case ? context.outputFile(stem + "_load_case.json") : "";
  std::map<int, std::filesystem::path> load_inp;
  if (load_case)
    for (int sign : spec.options.signs)
      load_inp[sign] = context.outputFile(stem + "_" + signWord(sign) + "_load_case.inp");
  context.report(0.0);
  const WorstCaseResult result =
      solveWorstCase(model, spec.resolved, spec.options, [&](double f) { context.report(0.95 * f); });
  const MotorInputs inputs = motorInputs(model, spec.options.control_points, spec.options.t_end,
                                         spec.options.move_hexapod, spec.options.move_axes);

  const std::vector<SignDuty> duties = worstCaseMotorDuties(model, inputs, spec.resolved, result);
  for (const WorstCaseSign& sign : result.signs) {
    if (sign.best_run < 0 || sign.motion.time.empty()) continue;  // nothing feasible to show
    const MotorDuty* duty = nullptr;
    for (const SignDuty& d : duties)
      if (d.sign == sign.sign) duty = &d.duty;
    writeWorstCaseMotionCsv(model, inputs, spec.resolved, sign.motion, trajectory_csv.at(sign.sign), duty);
    outcome.files.push_back(trajectory_csv.at(sign.sign).filename().string());
  }
  writeWorstCaseRunsCsv(result, runs_csv);
  outcome.files.push_back(runs_csv.filename().string());
  writeWorstCaseHistoryCsv(result, history_csv);
  outcome.files.push_back(history_csv.filename().string());
  nlohmann::json load_table;  // the report's load-case table: the document with each sign's FE include
  if (load_case) {
    load_table = loadCaseDocument(spec.resolved, result);
    writeJsonFileAtomically(load_table, load_json);
    outcome.files.push_back(load_json.filename().string());
    load_table.erase("software");
    for (const auto& [sign, path] : load_inp) {
      const std::string include = loadCaseInclude(spec.resolved, result, sign);
      if (include.empty()) continue;  // nothing feasible for this sign
      writeTextFileAtomically(include, path);
      outcome.files.push_back(path.filename().string());
      load_table["signs"][signWord(sign)]["fe_include"] = path.filename().string();
    }
  }

  worstCaseMetrics(context.project.model, result, outcome.metrics, outcome.units);
  motorDutyMetrics(duties, outcome.metrics, outcome.units);
  outcome.tables = {{"runs", worstCaseRunsTable(result)}, {"active_limits", worstCaseActiveLimits(result)}};
  if (!duties.empty()) outcome.tables["motor_duty"] = motorDutyTable(duties);
  if (!result.screening.empty()) outcome.tables["screening"] = worstCaseScreeningTable(result);
  const std::string simulated =
      spec.simulate && !load_case ? simulateBestMotions(model, inputs, spec, result, outcome) : std::string();
  if (load_case) outcome.tables["load_case"] = load_table;
  outcome.figures = worstCaseFigures(inputs, result, stem);
  if (!duties.empty()) {
    std::vector<DutyTrace> traces;
    for (const SignDuty& d : duties) traces.push_back({std::string("maximising ") + signWord(d.sign), &d.duty});
    outcome.figures.push_back(motorDutyFigure(model.serial_axes[spec.resolved.axis], traces, stem));
  }
  for (const Figure& figure : outcome.figures) context.outputFile(figure.file);
  outcome.message = worstCaseSummary(result) + motorVerdict(duties) + legForceVerdict(model, result) + simulated;
  if (!result.ok) outcome.status = "failed";
  context.report(1.0);
}

}  // namespace stewart
