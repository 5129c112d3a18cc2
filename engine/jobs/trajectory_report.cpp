#include "engine/jobs/trajectory_report.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <system_error>

#include "engine/core/error.hpp"
#include "engine/core/output_file.hpp"
#include "engine/jobs/report.hpp"

namespace stewart {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr const char* kAxisNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

using Kind = TrajectoryViolation::Kind;
constexpr Kind kKinds[] = {Kind::Position,  Kind::Velocity,  Kind::Acceleration,
                           Kind::LowerCone, Kind::UpperCone, Kind::Unreachable};

// JSON null for non-finite numbers (JSON has no inf/NaN).
nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

double columnAbsMax(const Eigen::MatrixXd& m, int c) {
  double peak = 0.0;
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    if (std::isfinite(m(r, c))) peak = std::max(peak, std::abs(m(r, c)));
  return peak;
}

double absMax(const Eigen::MatrixXd& m) {
  double peak = 0.0;
  for (int c = 0; c < m.cols(); ++c) peak = std::max(peak, columnAbsMax(m, c));
  return peak;
}

// Worst margin of one kind over all actuators, with where it occurred.
struct WorstEntry {
  const LimitSummary::Entry* entry = nullptr;
  int actuator = -1;
  int violating_samples = 0;
  int intervals = 0;
};

WorstEntry worstOf(const LimitSummary& summary, Kind kind) {
  WorstEntry worst;
  for (int i = 0; i < static_cast<int>(summary.actuators.size()); ++i) {
    const LimitSummary::Entry& e = summary.at(i, kind);
    if (!e.checked) continue;
    worst.violating_samples += e.violating_samples;
    worst.intervals += e.intervals;
    if (!worst.entry || e.margin < worst.entry->margin) {
      worst.entry = &e;
      worst.actuator = i;
    }
  }
  return worst;
}

nlohmann::json rangeJson(const TrajectoryAnalysis& a) {
  nlohmann::json range = nlohmann::json::object();
  for (int c = 0; c < 6; ++c) {
    const bool angle = c >= kRoll;
    const double scale = angle ? kRadToDeg : 1.0;
    const auto put = [&](const std::string& suffix, double factor) {
      range[std::string(kAxisNames[c]) + suffix] = {{"min", a.minimum[c] * factor},
                                                    {"max", a.maximum[c] * factor},
                                                    {"span", (a.maximum[c] - a.minimum[c]) * factor}};
    };
    put(angle ? "_rad" : "_m", 1.0);
    if (angle) put("_deg", scale);
  }
  return range;
}

nlohmann::json actuatorsJson(const Model& model, const TrajectoryAnalysis& a) {
  const ActuatorTrajectory& q = a.actuators;
  nlohmann::json list = nlohmann::json::array();
  for (int i = 0; i < model.legCount(); ++i) {
    double lo = INFINITY, hi = -INFINITY;
    for (Eigen::Index k = 0; k < q.position.rows(); ++k) {
      if (!std::isfinite(q.position(k, i))) continue;
      lo = std::min(lo, q.position(k, i));
      hi = std::max(hi, q.position(k, i));
    }
    list.push_back({{"actuator", i + 1},
                    {"min_" + actuatorUnitSuffix(model, 0), finiteOrNull(lo)},
                    {"max_" + actuatorUnitSuffix(model, 0), finiteOrNull(hi)},
                    {"peak_velocity_" + actuatorUnitSuffix(model, 1), columnAbsMax(q.velocity, i)},
                    {"peak_acceleration_" + actuatorUnitSuffix(model, 2), columnAbsMax(q.acceleration, i)}});
  }
  return list;
}

// The motion-limit kinds of one pose coordinate (or the condition number),
// each as "<subject>_<what>": "yaw_velocity", "z_range", "condition_number".
struct MotionEntry {
  std::string key;   // e.g. "yaw_velocity"
  std::string unit;  // "rad/s", "m", "1"
  const LimitSummary::Entry* entry;
};

// "rad/s^2" -> "rad_per_s2", as the keys' unit suffixes are written (actuatorUnitSuffix).
std::string unitSuffix(const std::string& unit) {
  std::string out;
  for (char c : unit)
    if (c == '/')
      out += "_per_";
    else if (c != '^')
      out += c;
  return out;
}

std::vector<MotionEntry> motionEntries(const LimitSummary& summary) {
  std::vector<MotionEntry> out;
  constexpr std::pair<Kind, const char*> kinds[] = {
      {Kind::PoseRange, "range"}, {Kind::PoseVelocity, "velocity"}, {Kind::PoseAcceleration, "acceleration"}};
  for (int c = 0; c < 6; ++c)
    for (const auto& [kind, what] : kinds) {
      const LimitSummary::Entry& e = summary.at(c, kind);
      if (!e.checked) continue;
      const std::string base = c >= kRoll ? "rad" : "m";
      const std::string unit = kind == Kind::PoseRange      ? base
                               : kind == Kind::PoseVelocity ? base + "/s"
                                                            : base + "/s^2";
      out.push_back({std::string(kAxisNames[c]) + "_" + what, unit, &e});
    }
  if (summary.condition.checked) out.push_back({"condition_number", "1", &summary.condition});
  return out;
}

nlohmann::json motionLimitsJson(const LimitSummary& summary) {
  nlohmann::json out = nlohmann::json::object();
  for (const MotionEntry& m : motionEntries(summary))
    out[m.key] = {{"violating_samples", m.entry->violating_samples},
                  {"intervals", m.entry->intervals},
                  {"worst_margin", finiteOrNull(m.entry->margin)},
                  {"unit", m.unit},
                  {"at_time_s", finiteOrNull(m.entry->time)}};
  return out;
}

nlohmann::json limitsJson(const Model& model, const TrajectoryAnalysis& a) {
  nlohmann::json kinds = nlohmann::json::object();
  for (Kind kind : kKinds) {
    const WorstEntry w = worstOf(a.summary, kind);
    if (!w.entry) continue;
    nlohmann::json& entry = kinds[trajectoryViolationKindName(kind)];
    entry = {{"violating_samples", w.violating_samples}, {"intervals", w.intervals}};
    // Closure has no margin: a leg closes or it does not.
    if (kind == Kind::Unreachable) continue;
    entry["worst_margin_" + violationUnitSuffix(model, kind)] = finiteOrNull(w.entry->margin);
    entry["at_time_s"] = finiteOrNull(w.entry->time);
    entry["actuator"] = w.actuator + 1;
  }
  nlohmann::json violations = nlohmann::json::array();
  for (const TrajectoryViolation& v : a.violations) violations.push_back(v.describe());
  nlohmann::json motion = motionLimitsJson(a.summary);
  return {{"within_limits", a.summary.withinLimits()},
          {"kinds", kinds},
          {"motion_limits", motion},
          {"reported_violations", violations},
          {"note",
           "margin < 0 is a violation; intervals beyond max_reports per kind and actuator are counted, "
           "not listed"}};
}

}  // namespace

std::string violationUnitSuffix(const Model& model, TrajectoryViolation::Kind kind) {
  switch (kind) {
    case Kind::Position:
      return actuatorUnitSuffix(model, 0);
    case Kind::Velocity:
      return actuatorUnitSuffix(model, 1);
    case Kind::Acceleration:
      return actuatorUnitSuffix(model, 2);
    case Kind::LowerCone:
    case Kind::UpperCone:
      return "rad";
    case Kind::Unreachable:
      return "samples";
    case Kind::PoseRange:  // per coordinate, in motionEntries
    case Kind::PoseVelocity:
    case Kind::PoseAcceleration:
    case Kind::ConditionNumber:
      break;
  }
  return "";
}

nlohmann::json trajectorySummaryJson(const Model& model, const TrajectorySpec& spec, const BuiltTrajectory& built,
                                     const TrajectoryAnalysis& analysis) {
  const PoseTrajectory& t = built.trajectory;
  nlohmann::json conditioning = nlohmann::json::array();
  for (const ConditioningStep& step : spec.conditioning) conditioning.push_back(describeConditioningStep(step));
  nlohmann::json summary = {{"trajectory", spec.name},
                            {"type", spec.type},
                            {"origin", t.origin},
                            {"notes", built.notes},
                            {"conditioning", conditioning},
                            {"samples", t.sampleCount()},
                            {"start_s", t.times.front()},
                            {"duration_s", t.duration()},
                            {"rate_hz", analysis.mean_rate_hz},
                            {"uniform_sampling", analysis.uniform},
                            {"range", rangeJson(analysis)},
                            {"actuator_unit", model.actuatorUnit()},
                            {"actuators", actuatorsJson(model, analysis)},
                            {"limits", limitsJson(model, analysis)}};
  if (built.fit_scale) summary["fit_scale"] = *built.fit_scale;
  if (!built.fit_binding.empty()) summary["fit_binding"] = built.fit_binding;
  return summary;
}

void trajectoryMetrics(const Model& model, const BuiltTrajectory& built, const TrajectoryAnalysis& analysis,
                       nlohmann::json& metrics, nlohmann::json& units) {
  const auto put = [&](const std::string& key, const nlohmann::json& value, const std::string& unit) {
    metrics[key] = value;
    if (!unit.empty()) units[key] = unit;
  };
  const PoseTrajectory& t = built.trajectory;
  put("samples", t.sampleCount(), "");
  put("duration_s", t.duration(), "s");
  put("rate_hz", analysis.mean_rate_hz, "Hz");
  for (int c = 0; c < 6; ++c) {
    const std::string axis = kAxisNames[c];
    const bool angle = c >= kRoll;
    put(axis + "_min" + (angle ? "_rad" : "_m"), analysis.minimum[c], angle ? "rad" : "m");
    put(axis + "_max" + (angle ? "_rad" : "_m"), analysis.maximum[c], angle ? "rad" : "m");
    if (!angle) continue;
    put(axis + "_min_deg", analysis.minimum[c] * kRadToDeg, "deg");
    put(axis + "_max_deg", analysis.maximum[c] * kRadToDeg, "deg");
  }
  put("peak_actuator_velocity_" + actuatorUnitSuffix(model, 1), absMax(analysis.actuators.velocity),
      unitFromSuffix(actuatorUnitSuffix(model, 1)));
  put("peak_actuator_acceleration_" + actuatorUnitSuffix(model, 2), absMax(analysis.actuators.acceleration),
      unitFromSuffix(actuatorUnitSuffix(model, 2)));
  put("within_limits", analysis.summary.withinLimits(), "");
  int intervals = 0;
  for (Kind kind : kKinds) {
    const WorstEntry w = worstOf(analysis.summary, kind);
    intervals += w.intervals;
    if (!w.entry || kind == Kind::Unreachable) continue;
    const std::string unit = violationUnitSuffix(model, kind);
    put(std::string(trajectoryViolationKindName(kind)) + "_worst_margin_" + unit, finiteOrNull(w.entry->margin),
        unitFromSuffix(unit));
  }
  for (const MotionEntry& m : motionEntries(analysis.summary)) {
    intervals += m.entry->intervals;
    const std::string suffix = m.unit == "1" ? "" : "_" + unitSuffix(m.unit);
    put(m.key + "_worst_margin" + suffix, finiteOrNull(m.entry->margin), m.unit == "1" ? "" : m.unit);
  }
  put("unreachable_samples", worstOf(analysis.summary, Kind::Unreachable).violating_samples, "");
  put("violation_intervals", intervals, "");
  if (built.fit_scale) put("fit_scale", *built.fit_scale, "");
}

void writeTrajectoryCsv(const Model& model, const BuiltTrajectory& built, const TrajectoryAnalysis& analysis,
                        const std::filesystem::path& path) {
  const PoseTrajectory& t = built.trajectory;
  const ActuatorTrajectory& q = analysis.actuators;
  const int n = model.legCount();
  AtomicFile file(path);
  {
    std::ofstream out(file.temporaryPath(), std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot write trajectory CSV");
    out << "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad";
    for (int d = 0; d < 3; ++d)
      for (int i = 1; i <= n; ++i)
        out << ',' << (d == 0 ? "q" : d == 1 ? "qd" : "qdd") << i << '_' << actuatorUnitSuffix(model, d);
    out << '\n';
    for (int k = 0; k < t.sampleCount(); ++k) {
      out << formatShortest(t.times[k]);
      for (int c = 0; c < 6; ++c) out << ',' << formatShortest(t.poses[k][c]);
      for (const Eigen::MatrixXd* m : {&q.position, &q.velocity, &q.acceleration})
        for (int i = 0; i < n; ++i) out << ',' << formatShortest((*m)(k, i));
      out << '\n';
    }
    out.close();
    if (!out) throw InputError(path.string() + ": failed writing trajectory CSV");
  }
  file.commit();
}

}  // namespace stewart
