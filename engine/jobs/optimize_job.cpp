#include "engine/jobs/optimize_job.hpp"

#include <map>

#include "engine/jobs/optimize_report.hpp"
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
  std::string legs_driven;  // the legs' cylinders, when the job names them
  std::vector<SignLegDrive> legs;
  if (spec.leg_drive) {
    legs = legDriveDuties(*spec.leg_drive, result);
    legDriveMetrics(legs, outcome.metrics, outcome.units);
    legs_driven = legDriveVerdict(*spec.leg_drive, legs);
  }
  std::string simulated;  // the simulation's verdict for the message
  if (spec.simulate && !load_case) {
    const std::vector<SignSimulation> simulations =
        worstCaseSimulations(model, inputs, spec.resolved, result, spec.options.gravity);
    simulationMetrics(simulations, outcome.metrics, outcome.units);
    outcome.tables["simulation"] = simulationTable(simulations);
    simulated = simulationVerdict(simulations);
  }
  if (load_case) outcome.tables["load_case"] = load_table;
  outcome.figures = worstCaseFigures(inputs, result, stem);
  if (!duties.empty()) {
    std::vector<DutyTrace> traces;
    for (const SignDuty& d : duties) traces.push_back({std::string("maximising ") + signWord(d.sign), &d.duty});
    outcome.figures.push_back(motorDutyFigure(model.serial_axes[spec.resolved.axis], traces, stem));
  }
  if (!legs.empty()) {
    std::vector<CylinderTrace> traces;
    for (const SignLegDrive& d : legs)
      traces.push_back({std::string("maximising ") + signWord(d.sign) + ": leg " + std::to_string(d.leg + 1), &d.duty});
    outcome.figures.push_back(legDriveFigure(*spec.leg_drive, "rexroth_emc100", traces, stem));
  }
  for (const Figure& figure : outcome.figures) context.outputFile(figure.file);
  outcome.message =
      worstCaseSummary(result) + motorVerdict(duties) + legForceVerdict(model, result) + legs_driven + simulated;
  if (!result.ok) outcome.status = "failed";
  context.report(1.0);
}

}  // namespace stewart
