#include "engine/jobs/optimize_report.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <vector>

#include "engine/jobs/report.hpp"
#include "engine/jobs/run.hpp"
#include "engine/kinematics/kinematics.hpp"

namespace stewart {
namespace {

constexpr const char* kAxes[3] = {"x", "y", "z"};

nlohmann::json nullable(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

void put(nlohmann::json& metrics, nlohmann::json& units, const std::string& key, double value,
         const std::string& unit) {
  metrics[key] = nullable(value);
  if (!unit.empty()) units[key] = unit;
}

const WorstCaseRun* bestRun(const WorstCaseResult& result, const WorstCaseSign& sign) {
  return sign.best_run >= 0 && sign.best_run < static_cast<int>(result.runs.size()) ? &result.runs[sign.best_run]
                                                                                    : nullptr;
}

// The Ipopt status reported for a sign: its best run's, else its first run's
// (no run reached a feasible point).
std::string signStatus(const WorstCaseResult& result, const WorstCaseSign& sign) {
  if (const WorstCaseRun* best = bestRun(result, sign)) return best->solve.status;
  for (const WorstCaseRun& run : result.runs)
    if (run.sign == sign.sign) return run.solve.status;
  return "NOT_RUN";
}

// The |value| the peaks are compared with: the static estimate (axis) or the
// value at rest (load case); 0 when there is nothing to compare with, as for a
// moment that vanishes at rest by symmetry and is left with round-off only
// (below a millionth of the largest peak), where a ratio would be noise.
double staticReference(const WorstCaseResult& result) {
  double largest_peak = 0.0;
  for (const WorstCaseRun& run : result.runs)
    if (run.feasible && std::isfinite(run.peak_value)) largest_peak = std::max(largest_peak, std::abs(run.peak_value));
  const double reference = std::abs(result.static_estimate.value);
  return reference > 1e-6 * largest_peak ? reference : 0.0;
}

// The motion sample nearest to time t.
Eigen::Index sampleAt(const MotionSamples& motion, double t) {
  Eigen::Index best = 0;
  for (std::size_t k = 0; k < motion.time.size(); ++k)
    if (std::abs(motion.time[k] - t) < std::abs(motion.time[best] - t)) best = static_cast<Eigen::Index>(k);
  return best;
}

std::string joinCsv(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (c) line += ',';
    line += cells[c];
  }
  return line + '\n';
}

std::vector<std::string> motionHeader(const Model& model, const MotorInputs& inputs,
                                      const WorstCaseObjective& objective, const MotionSamples& motion) {
  std::vector<std::string> header{"t_s"};
  for (const MotorInput& m : inputs.motors) {
    const std::string unit = m.unit();
    header.push_back(m.id + "_" + unit);
    header.push_back(m.id + "_" + unit + "_per_s");
    header.push_back(m.id + "_" + unit + "_per_s2");
  }
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k)
    header.push_back(serialAxisId(static_cast<int>(k)) + "_torque_N_m");
  header.push_back("value_" + unitKeySuffix(objective.unit()));
  if (motion.load_wrench.cols() == 6)
    for (const char* c : {"fx_N", "fy_N", "fz_N", "mx_N_m", "my_N_m", "mz_N_m"}) header.push_back(c);
  const std::pair<const Eigen::MatrixXd*, const char*> vectors[3] = {
      {&motion.point_acceleration, "a"}, {&motion.angular_acceleration, "alpha"}, {&motion.gravity, "g"}};
  for (const auto& [matrix, prefix] : vectors) {
    if (matrix->cols() != 3) continue;
    const std::string unit = matrix == &motion.angular_acceleration ? "_rad_per_s2" : "_m_per_s2";
    for (const char* axis : kAxes) header.push_back(std::string(prefix) + axis + unit);
  }
  return header;
}

void appendRow(std::string& out, const Eigen::MatrixXd& m, Eigen::Index k) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    out += ',';
    out += formatShortest(m(k, c));
  }
}

nlohmann::json vectorAt(const Eigen::MatrixXd& m, Eigen::Index k) {
  if (m.cols() != 3 || k >= m.rows()) return nullptr;
  return nlohmann::json::array({nullable(m(k, 0)), nullable(m(k, 1)), nullable(m(k, 2))});
}

nlohmann::json runToJson(const WorstCaseRun& run, const std::string& u) {
  return {{"sign", signWord(run.sign)},
          {"start", run.start + 1},
          {"peak_instant_s", run.peak_instant_s},
          {"ipopt_status", run.solve.status},
          {"converged", run.solve.converged},
          {"feasible", run.feasible},
          {"best_iterate", run.best_iterate},
          {"iterations", run.solve.iterations},
          {"objective_evaluations", run.solve.objective_evaluations},
          {"gradient_evaluations", run.solve.gradient_evaluations},
          {"constraint_evaluations", run.solve.constraint_evaluations},
          {"jacobian_evaluations", run.solve.jacobian_evaluations},
          {"wall_time_s", run.solve.wall_time_s},
          {"optimiser_value_" + u, nullable(run.optimiser_value)},
          {"peak_value_" + u, nullable(run.peak_value)},
          {"peak_time_s", nullable(run.peak_time_s)},
          {"max_relative_violation", nullable(run.limits.max_relative_violation)},
          {"worst_violation", run.limits.worst},
          {"refinements", run.refinements},
          {"peak_moves", run.peak_moves},
          {"constraint_samples", run.constraint_samples}};
}

// The columns of <job>_runs.csv in runToJson's order (nlohmann::json sorts keys).
std::vector<std::string> runColumns(const std::string& u) {
  return {"sign",
          "start",
          "peak_instant_s",
          "ipopt_status",
          "converged",
          "feasible",
          "best_iterate",
          "iterations",
          "objective_evaluations",
          "gradient_evaluations",
          "constraint_evaluations",
          "jacobian_evaluations",
          "wall_time_s",
          "optimiser_value_" + u,
          "peak_value_" + u,
          "peak_time_s",
          "max_relative_violation",
          "worst_violation",
          "refinements",
          "peak_moves",
          "constraint_samples"};
}

std::string csvValue(const nlohmann::json& value) {
  if (value.is_string()) return csvCell(value.get<std::string>());
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_integer()) return std::to_string(value.get<std::int64_t>());
  if (value.is_number()) return formatShortest(value.get<double>());
  return "";  // null: an empty cell
}

nlohmann::json activeLimitToJson(const ActiveLimit& a) {
  return {{"motor", a.motor},   {"limit", a.limit},       {"first_s", a.first_s},
          {"last_s", a.last_s}, {"fraction", a.fraction}, {"at_peak", a.at_peak}};
}

// The wrench at sample k as {"fx_N": .., "mx_N_m": ..}.
nlohmann::json wrenchAt(const MotionSamples& motion, Eigen::Index k) {
  nlohmann::json wrench = nlohmann::json::object();
  if (motion.load_wrench.cols() != 6 || k >= motion.load_wrench.rows()) return wrench;
  for (int c = 0; c < 6; ++c)
    wrench[std::string(loadComponentName(c)) + "_" + unitKeySuffix(loadComponentUnit(c))] =
        nullable(motion.load_wrench(k, c));
  return wrench;
}

nlohmann::json loadCaseToJson(const LoadCase& load) {
  return {{"name", load.name},
          {"cut", serialAxisId(load.cut_axis)},
          {"frame", loadFrameName(load.frame)},
          {"point_m", vec3ToJson(load.point)},
          {"component", loadComponentName(load.component)},
          {"unit", loadComponentUnit(load.component)},
          {"note", load.note},
          {"description", describeLoadCase(load)}};
}

std::string formatValue(double v, int precision, bool sign = false) {
  std::ostringstream s;
  s << std::setprecision(precision);
  if (sign) s << std::showpos;
  s << v;
  return s.str();
}

std::string convergenceSummary(const WorstCaseResult& result) {
  const int starts = result.options.starts;
  bool all = true;
  for (const WorstCaseSign& sign : result.signs) all = all && sign.converged_runs == starts;
  std::string text = std::to_string(starts) + (starts == 1 ? " start per sign" : " starts per sign");
  if (all) return text + (starts == 1 ? " converged" : " all converged");
  for (std::size_t i = 0; i < result.signs.size(); ++i) {
    text += i == 0 ? ", converged: " : ", ";
    text += signWord(result.signs[i].sign);
    text += ' ';
    text += std::to_string(result.signs[i].converged_runs);
    text += " of ";
    text += std::to_string(starts);
  }
  return text;
}

}  // namespace

const char* signWord(int sign) {
  return sign < 0 ? "negative" : "positive";
}

std::string unitKeySuffix(const std::string& unit) {
  std::string suffix = unit;
  std::replace(suffix.begin(), suffix.end(), ' ', '_');
  return suffix;
}

void writeWorstCaseMotionCsv(const Model& model, const MotorInputs& inputs, const WorstCaseObjective& objective,
                             const MotionSamples& motion, const std::filesystem::path& path, const MotorDuty* duty) {
  assert(!duty || duty->time.size() == motion.time.size());
  std::vector<std::string> header = motionHeader(model, inputs, objective, motion);
  if (duty) {
    const std::string axis = serialAxisId(objective.axis);
    header.push_back(axis + "_motor_rpm");
    header.push_back(axis + "_motor_torque_N_m");
  }
  std::string out = joinCsv(header);
  const Eigen::Index motors = motion.position.cols();
  for (std::size_t s = 0; s < motion.time.size(); ++s) {
    const auto k = static_cast<Eigen::Index>(s);
    out += formatShortest(motion.time[s]);
    for (Eigen::Index i = 0; i < motors; ++i)
      for (const Eigen::MatrixXd* m : {&motion.position, &motion.velocity, &motion.acceleration}) {
        out += ',';
        out += formatShortest((*m)(k, i));
      }
    appendRow(out, motion.axis_torques, k);
    out += ',';
    out += formatShortest(s < motion.value.size() ? motion.value[s] : std::nan(""));
    for (const Eigen::MatrixXd* m :
         {&motion.load_wrench, &motion.point_acceleration, &motion.angular_acceleration, &motion.gravity})
      if (m->rows() > k) appendRow(out, *m, k);
    if (duty) {
      out += ',';
      out += formatShortest(duty->speed[s] * 60.0 / (2.0 * std::numbers::pi));
      out += ',';
      out += formatShortest(duty->torque[s]);
    }
    out += '\n';
  }
  writeTextFileAtomically(out, path);
}

PeakLegForce peakLegForce(const MotionSamples& motion) {
  PeakLegForce peak;
  for (Eigen::Index k = 0; k < motion.leg_forces.rows(); ++k)
    for (Eigen::Index i = 0; i < motion.leg_forces.cols(); ++i) {
      const double f = motion.leg_forces(k, i);
      if (std::isfinite(f) && (peak.leg < 0 || std::abs(f) > std::abs(peak.force))) {
        peak.force = f;
        peak.leg = static_cast<int>(i);
        peak.time_s = motion.time[k];
      }
    }
  return peak;
}

void legForceMetrics(const Model& model, const PeakLegForce& peak, const std::string& sign_prefix,
                     nlohmann::json& metrics, nlohmann::json& units) {
  if (peak.leg < 0) return;
  const char* unit = model.isRotary() ? "N m" : "N";
  const std::string suffix = model.isRotary() ? "_N_m" : "_N";
  put(metrics, units, sign_prefix + "_peak_leg_force" + suffix, peak.force, unit);
  put(metrics, units, sign_prefix + "_peak_leg_force_time_s", peak.time_s, "s");
  metrics[sign_prefix + "_peak_leg_force_leg"] = peak.leg + 1;
  const double limit = model.actuator_limits.at(peak.leg).max_force;
  if (limit > 0.0) metrics[sign_prefix + "_leg_force_margin"] = 1.0 - std::abs(peak.force) / limit;
}

std::string legForceVerdict(const Model& model, const WorstCaseResult& result) {
  std::string text;
  for (const WorstCaseSign& sign : result.signs) {
    if (sign.best_run < 0) continue;
    const PeakLegForce peak = peakLegForce(sign.motion);
    if (peak.leg < 0) continue;
    const double limit = model.actuator_limits.at(peak.leg).max_force;
    // Bounded leg forces meet their limit within the constraint tolerance.
    const double allowed =
        result.options.limit_leg_forces ? limit * (1.0 + result.options.constraint_tolerance) : limit;
    if (!(limit > 0.0 && std::abs(peak.force) > allowed)) continue;
    std::ostringstream s;
    s.precision(3);
    s << "; " << signWord(sign.sign) << ": leg " << peak.leg + 1 << " needs " << std::abs(peak.force)
      << (model.isRotary() ? " N m" : " N") << " at " << peak.time_s << " s, above its " << limit
      << (model.isRotary() ? " N m" : " N") << (result.options.limit_leg_forces ? "" : " (limit_leg_forces is off)");
    text += s.str();
  }
  return text;
}

nlohmann::json worstCaseRunsTable(const WorstCaseResult& result) {
  const std::string u = unitKeySuffix(result.unit);
  nlohmann::json runs = nlohmann::json::array();
  for (const WorstCaseRun& run : result.runs) runs.push_back(runToJson(run, u));
  return runs;
}

nlohmann::json worstCaseScreeningTable(const WorstCaseResult& result) {
  const std::string u = unitKeySuffix(result.unit);
  nlohmann::json rows = nlohmann::json::array();
  for (const WorstCaseRun& run : result.screening) {
    bool continued = false;
    for (const WorstCaseRun& full : result.runs)
      continued = continued || (full.sign == run.sign && full.start == run.start);
    rows.push_back({{"start", run.start + 1},
                    {"sign", signWord(run.sign)},
                    {"peak_instant_s", run.peak_instant_s},
                    {"value_at_instant_" + u, nullable(run.optimiser_value)},
                    {"iterations", run.solve.iterations},
                    {"wall_time_s", run.solve.wall_time_s},
                    {"continued", continued}});
  }
  return rows;
}

nlohmann::json worstCaseActiveLimits(const WorstCaseResult& result) {
  nlohmann::json limits = nlohmann::json::object();
  for (const WorstCaseSign& sign : result.signs) {
    nlohmann::json list = nlohmann::json::array();
    if (const WorstCaseRun* best = bestRun(result, sign))
      for (const ActiveLimit& a : best->limits.active) list.push_back(activeLimitToJson(a));
    limits[signWord(sign.sign)] = list;
  }
  return limits;
}

void writeWorstCaseRunsCsv(const WorstCaseResult& result, const std::filesystem::path& path) {
  const std::vector<std::string> columns = runColumns(unitKeySuffix(result.unit));
  std::string out = joinCsv(columns);
  for (const nlohmann::json& run : worstCaseRunsTable(result)) {
    std::vector<std::string> cells;
    for (const std::string& c : columns) cells.push_back(csvValue(run[c]));
    out += joinCsv(cells);
  }
  writeTextFileAtomically(out, path);
}

void writeWorstCaseHistoryCsv(const WorstCaseResult& result, const std::filesystem::path& path) {
  std::string out = joinCsv({"sign", "start", "iteration", "objective_" + unitKeySuffix(result.unit),
                             "primal_infeasibility", "dual_infeasibility", "barrier", "step"});
  for (const WorstCaseRun& run : result.runs)
    for (const IpoptIterate& it : run.history)
      out += joinCsv({signWord(run.sign), std::to_string(run.start + 1), std::to_string(it.iteration),
                      formatShortest(it.objective), formatShortest(it.primal_infeasibility),
                      formatShortest(it.dual_infeasibility), formatShortest(it.barrier), formatShortest(it.step)});
  writeTextFileAtomically(out, path);
}

// Comment lines of an input deck, wrapped at spaces to at most 100
// characters (CalculiX reads at most 132 per line).
std::string deckComment(const std::string& text) {
  std::string out, line = "**";
  std::istringstream words(text);
  for (std::string word; words >> word;) {
    if (line.size() + 1 + word.size() > 100 && line != "**") {
      out += line + "\n";
      line = "**";
    }
    line += " " + word;
  }
  return out + line + "\n";
}

std::string loadCaseInclude(const WorstCaseObjective& objective, const WorstCaseResult& result, int sign_value) {
  const WorstCaseSign* sign = nullptr;
  for (const WorstCaseSign& s : result.signs) sign = s.sign == sign_value ? &s : sign;
  const WorstCaseRun* best = sign ? bestRun(result, *sign) : nullptr;
  if (!best || sign->motion.load_wrench.rows() == 0) return "";
  const Eigen::Index k = sampleAt(sign->motion, best->peak_time_s);
  const LoadCase& load = objective.load;
  const auto number = [](double v) { return formatShortest(v); };
  const auto vector = [&](const Eigen::MatrixXd& m) {
    return number(m(k, 0)) + ", " + number(m(k, 1)) + ", " + number(m(k, 2));
  };
  const Eigen::MatrixXd& wrench = sign->motion.load_wrench;
  std::string text;
  text += deckComment("Stewart Workbench load case '" + load.name + "' (" + result.objective + "), " +
                      signWord(sign_value) + " sign: " + loadComponentName(load.component) + " " +
                      number(best->peak_value) + " " + result.unit + " at t = " + number(best->peak_time_s) +
                      " s of the worst-case motion; " + describeLoadCase(load) + ".");
  if (!load.note.empty()) text += deckComment(load.note);
  text +=
      deckComment("Loads on the structure that supports the cut (" + serialAxisId(load.cut_axis) +
                  "): the carried body's reaction, minus the wrench of <job>_load_case.json, in the axes of frame " +
                  loadFrameName(load.frame) + ", about the point (" + number(load.point.x()) + ", " +
                  number(load.point.y()) + ", " + number(load.point.z()) + ") m of that frame.");
  text += deckComment(
      "The including model defines the node sets LOAD_POINT (one node at that point: the forces, dofs 1-3) and "
      "LOAD_ROTATION (the ROT NODE of a *RIGID BODY with REF NODE LOAD_POINT: the moments, dofs 1-3; in Abaqus use "
      "dofs 4-6 of the reference point instead), in the axes of the load frame.");
  text += deckComment("Wrench on the carried body [N; N m]: " + vector(wrench.leftCols(3)) + "; " +
                      vector(wrench.rightCols(3)) + ".");
  text += deckComment("Carried body at the peak, in the load frame: point acceleration [m/s^2] " +
                      vector(sign->motion.point_acceleration) + "; angular acceleration [rad/s^2] " +
                      vector(sign->motion.angular_acceleration) + "; gravity [m/s^2] " + vector(sign->motion.gravity) +
                      ".");
  // Data fields of at most 20 characters (CalculiX reads them so): 11 digits.
  const auto field = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10E", v);
    return std::string(buffer);
  };
  text += "*CLOAD\n";
  for (int c = 0; c < 3; ++c) text += "LOAD_POINT, " + std::to_string(c + 1) + ", " + field(-wrench(k, c)) + "\n";
  text += "*CLOAD\n";
  for (int c = 0; c < 3; ++c)
    text += "LOAD_ROTATION, " + std::to_string(c + 1) + ", " + field(-wrench(k, 3 + c)) + "\n";
  return text;
}

nlohmann::json loadCaseDocument(const WorstCaseObjective& objective, const WorstCaseResult& result) {
  const std::string u = unitKeySuffix(result.unit);
  nlohmann::json doc;
  doc["software"] = softwareInfo();
  doc["objective"] = result.objective;
  doc["load_case"] = loadCaseToJson(objective.load);
  doc["conventions"] =
      "wrench through the cut on the body it carries, components in the load frame, moments about the point; "
      "accelerations of the point and of the frame's body without gravity, and gravity, in the load frame";
  doc["gravity_base_m_per_s2"] = vec3ToJson(result.options.gravity);
  doc["value_at_rest_" + u] = nullable(result.static_estimate.value);
  nlohmann::json signs = nlohmann::json::object();
  for (const WorstCaseSign& sign : result.signs) {
    nlohmann::json entry;
    const WorstCaseRun* best = bestRun(result, sign);
    entry["ok"] = best != nullptr && sign.converged_runs > 0;
    entry["converged"] = best != nullptr && best->ok();
    entry["ipopt_status"] = signStatus(result, sign);
    if (best && !sign.motion.time.empty()) {
      const Eigen::Index k = sampleAt(sign.motion, best->peak_time_s);
      entry["peak_" + u] = nullable(best->peak_value);
      entry["peak_time_s"] = nullable(best->peak_time_s);
      entry["wrench"] = wrenchAt(sign.motion, k);
      entry["point_acceleration_m_per_s2"] = vectorAt(sign.motion.point_acceleration, k);
      entry["angular_acceleration_rad_per_s2"] = vectorAt(sign.motion.angular_acceleration, k);
      entry["gravity_m_per_s2"] = vectorAt(sign.motion.gravity, k);
    }
    signs[signWord(sign.sign)] = entry;
  }
  doc["signs"] = signs;
  return doc;
}

namespace {

// Where the platform is at the peak: its offset from home per coordinate and
// the Jacobian's condition number there (what the motion limits bound).
void peakStateMetrics(const Model& model, const MotionSamples& motion, double peak_time, const std::string& s,
                      nlohmann::json& metrics, nlohmann::json& units) {
  if (motion.poses.empty()) return;
  const auto k = static_cast<std::size_t>(sampleAt(motion, peak_time));
  const Pose offset = offsetFromHome(model, motion.poses[k]);
  for (int c = 0; c < 6; ++c) {
    const std::string u = c >= 3 ? "rad" : "m";
    put(metrics, units, s + "_peak_" + poseCoordinateName(c) + "_offset_" + u, offset[c], u);
  }
  put(metrics, units, s + "_peak_condition_number", analyzeJacobian(model, motion.poses[k]).condition_number, "");
}

}  // namespace

void worstCaseMetrics(const Model& model, const WorstCaseResult& result, nlohmann::json& metrics,
                      nlohmann::json& units) {
  const std::string u = unitKeySuffix(result.unit);
  const StaticEstimate& estimate = result.static_estimate;
  if (estimate.applies) {
    put(metrics, units, "static_estimate_" + u, estimate.value, result.unit);
    put(metrics, units, "static_inertia_kg_m2", estimate.inertia, "kg m^2");
    put(metrics, units, "static_load_N_m", estimate.load, "N m");
    put(metrics, units, "static_alpha_rad_per_s2", estimate.alpha, "rad/s^2");
  } else {
    put(metrics, units, "static_value_" + u, estimate.value, result.unit);
  }
  const double reference = staticReference(result);
  for (const WorstCaseSign& sign : result.signs) {
    const std::string s = signWord(sign.sign);
    const WorstCaseRun* best = bestRun(result, sign);
    const double nan = std::nan("");
    const double peak = best ? best->peak_value : nan;
    put(metrics, units, s + "_peak_" + u, peak, result.unit);
    put(metrics, units, s + "_peak_time_s", best ? best->peak_time_s : nan, "s");
    put(metrics, units, s + "_ratio_to_static", reference > 0.0 ? std::abs(peak) / reference : nan, "");
    metrics[s + "_converged_starts"] = sign.converged_runs;
    const bool spread = sign.converged_runs > 0;
    put(metrics, units, s + "_best_" + u, spread ? sign.best : nan, result.unit);
    put(metrics, units, s + "_worst_" + u, spread ? sign.worst : nan, result.unit);
    put(metrics, units, s + "_median_" + u, spread ? sign.median : nan, result.unit);
    metrics[s + "_ipopt_status"] = signStatus(result, sign);
    if (best) peakStateMetrics(model, sign.motion, best->peak_time_s, s, metrics, units);
    if (best) legForceMetrics(model, peakLegForce(sign.motion), s, metrics, units);
  }
  SolveStatistics total;  // every solve, screening included: what the job cost
  std::vector<const WorstCaseRun*> solves;
  for (const auto* runs : {&result.screening, &result.runs})
    for (const WorstCaseRun& run : *runs) solves.push_back(&run);
  for (const WorstCaseRun* solve : solves) {
    const WorstCaseRun& run = *solve;
    total.iterations += run.solve.iterations;
    total.objective_evaluations += run.solve.objective_evaluations;
    total.gradient_evaluations += run.solve.gradient_evaluations;
    total.constraint_evaluations += run.solve.constraint_evaluations;
    total.jacobian_evaluations += run.solve.jacobian_evaluations;
    total.wall_time_s += run.solve.wall_time_s;
  }
  metrics["iterations"] = total.iterations;
  metrics["objective_evaluations"] = total.objective_evaluations;
  metrics["gradient_evaluations"] = total.gradient_evaluations;
  metrics["constraint_evaluations"] = total.constraint_evaluations;
  metrics["jacobian_evaluations"] = total.jacobian_evaluations;
  put(metrics, units, "solve_time_s", total.wall_time_s, "s");
  metrics["starts"] = result.options.starts;
  metrics["screening_starts"] = result.options.screening_starts;
  metrics["limit_leg_forces"] = result.options.limit_leg_forces;
}

std::vector<SignDuty> worstCaseMotorDuties(const Model& model, const MotorInputs& inputs,
                                           const WorstCaseObjective& objective, const WorstCaseResult& result) {
  std::vector<SignDuty> duties;
  if (objective.kind != WorstCaseObjective::Kind::AxisTorque) return duties;
  const SerialAxis& axis = model.serial_axes.at(objective.axis);
  const int column = inputs.leg_count + objective.axis;
  for (const WorstCaseSign& sign : result.signs) {
    const MotionSamples& m = sign.motion;
    if (sign.best_run < 0 || m.time.size() < 2) continue;
    const Eigen::VectorXd velocity = m.velocity.col(column), acceleration = m.acceleration.col(column),
                          torque = m.axis_torques.col(objective.axis);
    duties.push_back({sign.sign, motorDuty(axis, m.time, std::span(velocity.data(), velocity.size()),
                                           std::span(acceleration.data(), acceleration.size()),
                                           std::span(torque.data(), torque.size()))});
  }
  return duties;
}

void motorDutyMetrics(const std::vector<SignDuty>& duties, nlohmann::json& metrics, nlohmann::json& units) {
  constexpr double kRpm = 60.0 / (2.0 * 3.14159265358979323846);
  bool pass = true, rated = false;
  for (const SignDuty& d : duties) {
    const std::string s = std::string(signWord(d.sign)) + "_motor_";
    put(metrics, units, s + "peak_torque_N_m", d.duty.peak_torque, "N m");
    put(metrics, units, s + "rms_torque_N_m", d.duty.rms_torque, "N m");
    put(metrics, units, s + "peak_speed_rpm", d.duty.peak_speed * kRpm, "rpm");
    put(metrics, units, s + "mean_speed_rpm", d.duty.mean_speed * kRpm, "rpm");
    if (!d.duty.rated) continue;
    rated = true;
    pass = pass && d.duty.pass;
    put(metrics, units, s + "intermittent_margin", d.duty.intermittent_margin, "");
    put(metrics, units, s + "continuous_margin", d.duty.continuous_margin, "");
    put(metrics, units, s + "speed_margin", d.duty.speed_margin, "");
    if (d.duty.held) put(metrics, units, s + "brake_margin", d.duty.brake_margin, "");
    metrics["motor"] = d.duty.motor;
  }
  if (rated) metrics["motor_pass"] = pass;
}

nlohmann::json motorDutyTable(const std::vector<SignDuty>& duties) {
  nlohmann::json rows = nlohmann::json::array();
  for (const SignDuty& d : duties) {
    nlohmann::json row = {{"sign", std::string(signWord(d.sign))},
                          {"peak_torque_N_m", d.duty.peak_torque},
                          {"peak_torque_time_s", d.duty.peak_torque_time},
                          {"rms_torque_N_m", d.duty.rms_torque},
                          {"peak_speed_rad_per_s", d.duty.peak_speed},
                          {"mean_speed_rad_per_s", d.duty.mean_speed},
                          {"held", d.duty.held}};
    if (d.duty.rated) {
      row["motor"] = d.duty.motor;
      row["intermittent_margin"] = nullable(d.duty.intermittent_margin);
      row["continuous_margin"] = nullable(d.duty.continuous_margin);
      row["speed_margin"] = nullable(d.duty.speed_margin);
      row["brake_margin"] = nullable(d.duty.brake_margin);
      row["pass"] = d.duty.pass;
      row["verdict"] = d.duty.verdict;
    }
    rows.push_back(row);
  }
  return rows;
}

std::string worstCaseSummary(const WorstCaseResult& result) {
  if (!result.ok) {
    // The engine's own message has every sign's peak, status and convergence.
    std::string failed;
    for (const WorstCaseSign& sign : result.signs) {
      const WorstCaseRun* best = bestRun(result, sign);
      if (best && sign.converged_runs > 0) continue;
      failed += failed.empty() ? "" : ", ";
      failed += signWord(sign.sign);
      failed += best ? ": no start converged, Ipopt " : ": no feasible run, Ipopt ";
      failed += signStatus(result, sign);
    }
    std::string text = "failed (";
    text += failed.empty() ? std::string("no result") : failed;
    text += "): ";
    return text + result.message;
  }
  std::string text = result.objective + ": ";
  double largest_ratio = 0.0;
  for (std::size_t i = 0; i < result.signs.size(); ++i) {
    const WorstCaseRun* best_run = bestRun(result, result.signs[i]);
    if (!best_run) continue;  // not when ok, which needs every sign's best run
    const WorstCaseRun& best = *best_run;
    text += i ? ", " : "";
    text += formatValue(best.peak_value, 4, true);
    text += " " + result.unit + " at ";
    text += formatValue(best.peak_time_s, 3);
    text += " s";
    if (!best.ok()) text += " (an unconverged start's verified motion, Ipopt " + best.solve.status + ")";
    if (staticReference(result) > 0.0)
      largest_ratio = std::max(largest_ratio, std::abs(best.peak_value) / staticReference(result));
  }
  const bool axis = result.static_estimate.applies;
  text += axis ? "; static estimate " : "; at rest ";
  text += formatValue(staticReference(result) > 0.0 ? result.static_estimate.value : 0.0, 4);
  text += " " + result.unit;
  if (largest_ratio > 0.0) {
    text += " (x";
    text += formatValue(largest_ratio, 3);
    text += ')';
  }
  return text + "; " + convergenceSummary(result);
}

std::vector<SignSimulation> worstCaseSimulations(const Model& model, const MotorInputs& inputs,
                                                 const WorstCaseObjective& objective, const WorstCaseResult& result,
                                                 const Vec3& gravity) {
  std::vector<SignSimulation> simulations;
  if (objective.kind != WorstCaseObjective::Kind::AxisTorque) return simulations;
  for (const WorstCaseSign& sign : result.signs)
    if (sign.best_run >= 0)
      simulations.push_back(
          {sign.sign,
           simulateWorstCaseMotion(model, inputs, objective, result.runs[sign.best_run].control, sign.sign, gravity)});
  return simulations;
}

void simulationMetrics(const std::vector<SignSimulation>& simulations, nlohmann::json& metrics, nlohmann::json& units) {
  for (const SignSimulation& s : simulations) {
    const WorstCaseSimulation& sim = s.simulation;
    const std::string k = std::string(signWord(s.sign)) + "_simulated_";
    metrics[k + "status"] = simulationStatusName(sim.simulation.status);
    put(metrics, units, k + "peak_N_m", sim.delivered_peak, "N m");
    put(metrics, units, k + "peak_difference", sim.peak_difference, "");
    put(metrics, units, k + "rms_difference", sim.rms_difference, "");
    put(metrics, units, k + "largest_difference", sim.largest_difference, "");
    metrics[k + "saturated_samples"] = sim.saturated_samples;
    put(metrics, units, k + "max_axis_error_rad", sim.max_axis_error_rad, "rad");
  }
}

nlohmann::json simulationTable(const std::vector<SignSimulation>& simulations) {
  nlohmann::json table = nlohmann::json::array();
  for (const SignSimulation& s : simulations) {
    const WorstCaseSimulation& sim = s.simulation;
    table.push_back({{"sign", signWord(s.sign)},
                     {"status", simulationStatusName(sim.simulation.status)},
                     {"message", sim.simulation.message},
                     {"delivered_peak_N_m", nullable(sim.delivered_peak)},
                     {"delivered_peak_time_s", nullable(sim.delivered_peak_time)},
                     {"inverse_dynamics_peak_N_m", nullable(sim.id_peak)},
                     {"inverse_dynamics_peak_time_s", nullable(sim.id_peak_time)},
                     {"peak_difference", nullable(sim.peak_difference)},
                     {"rms_difference", nullable(sim.rms_difference)},
                     {"largest_difference", nullable(sim.largest_difference)},
                     {"largest_difference_time_s", nullable(sim.largest_difference_time)},
                     {"max_axis_error_rad", nullable(sim.max_axis_error_rad)},
                     {"max_leg_error", nullable(sim.max_leg_error)},
                     {"max_leg_error_time_s", nullable(sim.max_leg_error_time)},
                     {"saturated_samples", sim.saturated_samples},
                     {"max_leg_command", nullable(sim.max_leg_command)},
                     {"max_leg_command_time_s", nullable(sim.max_leg_command_time)},
                     {"max_loop_drift_m", sim.simulation.max_loop_drift_m}});
  }
  return table;
}

std::string simulationVerdict(const std::vector<SignSimulation>& simulations) {
  const SignSimulation* worst = nullptr;
  for (const SignSimulation& s : simulations)
    if (!worst || !(std::abs(s.simulation.peak_difference) <= std::abs(worst->simulation.peak_difference))) worst = &s;
  if (!worst) return "";
  const WorstCaseSimulation& sim = worst->simulation;
  if (!sim.completed()) return "; simulated " + std::string(signWord(worst->sign)) + ": " + sim.simulation.message;
  std::ostringstream text;
  text.precision(4);
  text << "; simulated with all motors: " << signWord(worst->sign) << " peak " << sim.delivered_peak << " N m ("
       << std::showpos << std::fixed << std::setprecision(1) << 100.0 * sim.peak_difference << std::noshowpos
       << " % of the inverse dynamics)";
  if (sim.saturated_samples > 0)
    text << ", actuators at their limit in " << sim.saturated_samples << " of " << sim.simulation.samples() << " steps";
  return text.str();
}

std::vector<SignLegDrive> legDriveDuties(const ElectricCylinderParams& drive, const WorstCaseResult& result) {
  std::vector<SignLegDrive> duties;
  for (const WorstCaseSign& sign : result.signs) {
    const MotionSamples& m = sign.motion;
    if (sign.best_run < 0 || m.time.size() < 2 || m.leg_forces.cols() < 6) continue;
    SignLegDrive out;
    out.sign = sign.sign;
    out.speed_margin = HUGE_VAL;
    for (int leg = 0; leg < 6; ++leg) {
      // Samples where the inverse dynamics has a force (forward kinematics converged).
      std::vector<double> time, rate, acceleration, force;
      for (Eigen::Index k = 0; k < m.leg_forces.rows(); ++k) {
        if (!std::isfinite(m.leg_forces(k, leg))) continue;
        time.push_back(m.time[k]);
        rate.push_back(m.velocity(k, leg));
        acceleration.push_back(m.acceleration(k, leg));
        force.push_back(m.leg_forces(k, leg));
      }
      if (time.size() < 2) continue;
      const CylinderDuty d = cylinderDuty(drive, time, rate, acceleration, force);
      if (out.leg < 0 || d.torque_margin < out.duty.torque_margin) {
        out.leg = leg;
        out.duty = d;
      }
      out.rms_torque = std::max(out.rms_torque, d.rms_torque);
      out.peak_speed = std::max(out.peak_speed, d.peak_speed);
      out.speed_margin = std::min(out.speed_margin, d.speed_margin);
    }
    if (out.leg >= 0) duties.push_back(out);
  }
  return duties;
}

void legDriveMetrics(const std::vector<SignLegDrive>& duties, nlohmann::json& metrics, nlohmann::json& units) {
  constexpr double kRpm = 60.0 / (2.0 * std::numbers::pi);
  for (const SignLegDrive& d : duties) {
    const std::string s = std::string(signWord(d.sign)) + "_leg_";
    put(metrics, units, s + "motor_peak_torque_N_m", d.duty.peak_torque, "N m");
    metrics[s + "motor_peak_torque_leg"] = d.leg + 1;
    put(metrics, units, s + "motor_peak_torque_time_s", d.duty.peak_torque_time, "s");
    put(metrics, units, s + "motor_rms_torque_N_m", d.rms_torque, "N m");
    put(metrics, units, s + "motor_peak_speed_rpm", d.peak_speed * kRpm, "rpm");
    put(metrics, units, s + "drive_torque_margin", d.duty.torque_margin, "");
    put(metrics, units, s + "drive_speed_margin", d.speed_margin, "");
  }
}

std::string legDriveVerdict(const ElectricCylinderParams& drive, const std::vector<SignLegDrive>& duties) {
  const SignLegDrive* worst = nullptr;
  for (const SignLegDrive& d : duties)
    if (!worst || d.duty.torque_margin < worst->duty.torque_margin) worst = &d;
  if (!worst) return "";
  constexpr double kRpm = 60.0 / (2.0 * std::numbers::pi);
  const double peak = drive.torque_constant_nm_per_a * drive.max_current_a;
  std::ostringstream s;
  s.precision(4);
  s << "; leg drives: " << signWord(worst->sign) << " " << worst->duty.peak_torque << " N m (leg " << worst->leg + 1
    << ")" << (worst->duty.torque_margin < 0.0 ? " above" : " of") << " their " << peak << " N m, "
    << worst->peak_speed * kRpm << " rpm" << (worst->speed_margin < 0.0 ? " above " : " of ")
    << drive.max_motor_speed_rad_s * kRpm << " rpm";
  return s.str();
}

}  // namespace stewart
