#include "engine/jobs/report.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>

#include "engine/core/error.hpp"
#include "engine/core/output_file.hpp"

namespace stewart {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr std::array<const char*, 6> kPoseNames{"x", "y", "z", "roll", "pitch", "yaw"};

bool isLegKind(LimitViolation::Kind kind) {
  using K = LimitViolation::Kind;
  return kind == K::Unreachable || kind == K::Stroke || kind == K::ActuatorAngle || kind == K::LowerCone ||
         kind == K::UpperCone;
}

std::string violationUnit(const Model& model, const LimitViolation& v) {
  using K = LimitViolation::Kind;
  switch (v.kind) {
    case K::Stroke:
      return "m";
    case K::Unreachable:
      return model.actuatorUnit();
    case K::FixedCoordinate:
    case K::PoseRange:
      return v.index < 3 ? "m" : "rad";
    case K::ConditionNumber:
      return "1";
    default:
      return "rad";
  }
}

}  // namespace

nlohmann::json poseToJson(const Pose& pose) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < 3; ++i) j[std::string(kPoseNames[i]) + "_m"] = pose[i];
  for (int i = 3; i < 6; ++i) j[std::string(kPoseNames[i]) + "_rad"] = pose[i];
  for (int i = 3; i < 6; ++i) j[std::string(kPoseNames[i]) + "_deg"] = pose[i] * kDegPerRad;
  return j;
}

nlohmann::json vec3ToJson(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

nlohmann::json mat3ToJson(const Mat3& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

nlohmann::json violationToJson(const Model& model, const LimitViolation& v) {
  nlohmann::json j;
  j["kind"] = violationKindName(v.kind);
  if (isLegKind(v.kind)) {
    j["leg"] = v.index + 1;
  } else if (v.kind == LimitViolation::Kind::SerialAxisRange) {
    // Serial axes are numbered after the legs, as in the 8-DOF paper (axes 7 and 8).
    j["axis"] = model.legCount() + v.index + 1;
    if (v.index >= 0 && v.index < static_cast<int>(model.serial_axes.size()))
      j["axis_name"] = model.serial_axes[v.index].name;
  } else if (v.kind != LimitViolation::Kind::ConditionNumber && v.index >= 0 && v.index < 6) {
    j["coordinate"] = kPoseNames[v.index];
  }
  j["value"] = v.value;
  j["limit"] = v.limit;
  j["unit"] = violationUnit(model, v);
  j["message"] = v.describe();
  return j;
}

nlohmann::json ikResultToJson(const Model& model, const Pose& pose, const IkResult& result) {
  nlohmann::json j;
  j["pose"] = poseToJson(pose);
  nlohmann::json actuators = nlohmann::json::array();
  // NaN (a leg that cannot close) becomes null in JSON.
  for (int i = 0; i < result.actuators.size(); ++i) actuators.push_back(result.actuators[i]);
  j["actuators"] = actuators;
  j["unit"] = model.actuatorUnit();
  if (model.isRotary()) {
    nlohmann::json deg = nlohmann::json::array();
    for (int i = 0; i < result.actuators.size(); ++i) deg.push_back(result.actuators[i] * kDegPerRad);
    j["actuators_deg"] = deg;
  }
  if (!result.axis_angles.empty()) j["axis_angles_rad"] = result.axis_angles;
  j["reachable"] = result.reachable;
  j["within_limits"] = result.withinLimits();
  nlohmann::json violations = nlohmann::json::array();
  for (const LimitViolation& v : result.violations) violations.push_back(violationToJson(model, v));
  j["violations"] = violations;
  return j;
}

const char* actuatorNoun(const Model& model) {
  return model.isRotary() ? "crank" : "leg";
}

std::string actuatorUnitSuffix(const Model& model, int derivative) {
  std::string s = model.actuatorUnit();
  if (derivative == 1) s += "_per_s";
  if (derivative == 2) s += "_per_s2";
  return s;
}

std::string unitFromSuffix(const std::string& suffix) {
  // Built by appending: g++ 12 warns falsely (-Wrestrict) on std::string::replace here.
  const std::string per = "_per_";
  std::string unit;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    if (suffix.compare(i, per.size(), per) == 0) {
      unit += '/';
      i += per.size() - 1;
    } else {
      if (suffix[i] == '2' || suffix[i] == '3') unit += '^';
      unit += suffix[i];
    }
  }
  return unit;
}

std::array<const char*, 3> workspaceAxisNames(WorkspaceResult::Mode mode) {
  if (mode == WorkspaceResult::Mode::Position) return {"x", "y", "z"};
  return {"roll", "pitch", "yaw"};
}

namespace {
const char* workspaceUnit(const WorkspaceResult& r) {
  return r.mode == WorkspaceResult::Mode::Position ? "m" : "rad";
}
}  // namespace

std::string workspaceMeasureKey(const WorkspaceResult& r) {
  const std::string unit = workspaceUnit(r);
  switch (r.measure_dimension) {
    case 0:
      return "points";
    case 1:
      return "length_" + unit;
    case 2:
      return "area_" + unit + "2";
    default:
      return "volume_" + unit + "3";
  }
}

void workspaceMetrics(const WorkspaceResult& r, nlohmann::json& metrics, nlohmann::json& units) {
  const std::int64_t grid_points =
      static_cast<std::int64_t>(r.grid.counts[0]) * r.grid.counts[1] * static_cast<std::int64_t>(r.grid.counts[2]);
  const std::string unit = workspaceUnit(r);
  metrics["mode"] = r.mode == WorkspaceResult::Mode::Position ? "position" : "orientation";
  metrics["grid_points"] = grid_points;
  metrics["reachable_points"] = r.reachable_count;
  metrics["reachable_fraction"] = grid_points > 0 ? static_cast<double>(r.reachable_count) / grid_points : 0.0;
  metrics["measure_dimension"] = r.measure_dimension;
  const std::string measure_key = workspaceMeasureKey(r);
  metrics[measure_key] = r.measure;
  if (r.measure_dimension > 0) units[measure_key] = unitFromSuffix(measure_key.substr(measure_key.find('_') + 1));
  const auto names = workspaceAxisNames(r.mode);
  const std::string fixed_unit = r.mode == WorkspaceResult::Mode::Position ? "rad" : "m";
  const auto fixed_names = workspaceAxisNames(
      r.mode == WorkspaceResult::Mode::Position ? WorkspaceResult::Mode::Orientation : WorkspaceResult::Mode::Position);
  for (int a = 0; a < 3; ++a) {
    const std::string key = std::string("fixed_") + fixed_names[a] + "_" + fixed_unit;
    metrics[key] = r.fixed[a];
    units[key] = fixed_unit;
  }
  if (r.reachable_count > 0) {
    for (int a = 0; a < 3; ++a) {
      const std::string lo = std::string("reachable_") + names[a] + "_min_" + unit;
      const std::string hi = std::string("reachable_") + names[a] + "_max_" + unit;
      metrics[lo] = r.reachable_lower[a];
      metrics[hi] = r.reachable_upper[a];
      units[lo] = unit;
      units[hi] = unit;
    }
  }
  // violation_counts is indexed in LimitViolation::Kind order.
  for (int k = 0; k < static_cast<int>(r.violation_counts.size()); ++k) {
    const auto kind = static_cast<LimitViolation::Kind>(k);
    metrics[std::string("points_failing_") + violationKindName(kind)] = r.violation_counts[k];
  }
}

nlohmann::json workspaceGridToJson(const WorkspaceResult& r) {
  const auto names = workspaceAxisNames(r.mode);
  const std::string unit = workspaceUnit(r);
  nlohmann::json grid = nlohmann::json::object();
  for (int a = 0; a < 3; ++a) {
    grid[names[a]] = {
        {"lower_" + unit, r.grid.lower[a]}, {"upper_" + unit, r.grid.upper[a]}, {"samples", r.grid.counts[a]}};
  }
  return grid;
}

void writeWorkspaceCsv(const WorkspaceResult& r, const std::filesystem::path& path) {
  AtomicFile file(path);
  std::ofstream out(file.temporaryPath(), std::ios::binary | std::ios::trunc);
  if (!out) throw InputError("cannot write workspace CSV '" + path.string() + "'");
  const auto names = workspaceAxisNames(r.mode);
  const char* unit = workspaceUnit(r);
  out << names[0] << '_' << unit << ',' << names[1] << '_' << unit << ',' << names[2] << '_' << unit << '\n';
  for (int k = 0; k < r.grid.counts[2]; ++k) {
    for (int j = 0; j < r.grid.counts[1]; ++j) {
      for (int i = 0; i < r.grid.counts[0]; ++i) {
        if (!r.reachable[r.index(i, j, k)]) continue;
        const auto p = r.point(i, j, k);
        out << formatShortest(p[0]) << ',' << formatShortest(p[1]) << ',' << formatShortest(p[2]) << '\n';
      }
    }
  }
  out.close();
  if (!out) throw InputError("failed writing workspace CSV '" + path.string() + "'");
  file.commit();
}

namespace {

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
}  // namespace

nlohmann::json envelopeDofsJson(const MotionEnvelope& envelope) {
  nlohmann::json dofs = nlohmann::json::array();
  for (const DofEnvelope& d : envelope.dofs) {
    const std::string u = d.coordinate >= 3 ? "rad" : "m";
    dofs.push_back({{"dof", kPoseNames[d.coordinate]},
                    {"min_" + u, d.min},
                    {"max_" + u, d.max},
                    {"min_limited_by", d.min_limit},
                    {"max_limited_by", d.max_limit},
                    {"max_velocity_" + u + "_per_s", finiteOrNull(d.max_velocity)},
                    {"velocity_limited_by", d.velocity_limit},
                    {"max_acceleration_" + u + "_per_s2", finiteOrNull(d.max_acceleration)},
                    {"acceleration_limited_by", d.acceleration_limit}});
    if (!envelope.combined_available) continue;
    nlohmann::json& row = dofs.back();
    row["combined_min_" + u] = d.combined_min;
    row["combined_max_" + u] = d.combined_max;
    row["combined_min_limited_by"] = d.combined_min_limit;
    row["combined_max_limited_by"] = d.combined_max_limit;
    row["combined_min_pose"] = std::vector<double>(d.combined_min_pose.begin(), d.combined_min_pose.end());
    row["combined_max_pose"] = std::vector<double>(d.combined_max_pose.begin(), d.combined_max_pose.end());
  }
  return dofs;
}

void envelopeMetrics(const MotionEnvelope& envelope, nlohmann::json& metrics, nlohmann::json& units) {
  for (const DofEnvelope& d : envelope.dofs) {
    const std::string u = d.coordinate >= 3 ? "rad" : "m";
    const std::string dof = kPoseNames[d.coordinate];
    const auto put = [&](const std::string& key, double value, const std::string& unit) {
      metrics[key] = finiteOrNull(value);
      units[key] = unit;
    };
    put(dof + "_min_" + u, d.min, u);
    put(dof + "_max_" + u, d.max, u);
    put(dof + "_max_velocity_" + u + "_per_s", d.max_velocity, u + "/s");
    put(dof + "_max_acceleration_" + u + "_per_s2", d.max_acceleration, u + "/s^2");
    if (!envelope.combined_available) continue;
    put(dof + "_combined_min_" + u, d.combined_min, u);
    put(dof + "_combined_max_" + u, d.combined_max, u);
  }
  metrics["condition_number_at_home"] = envelope.condition_number;
}

void writeEnvelopeCsv(const MotionEnvelope& envelope, const std::filesystem::path& path) {
  std::string text =
      "dof,unit,min,max,min_limited_by,max_limited_by,max_velocity_per_s,velocity_limited_by,max_acceleration_per_s2,"
      "acceleration_limited_by,combined_min,combined_max,combined_min_limited_by,combined_max_limited_by\n";
  for (const DofEnvelope& d : envelope.dofs) {
    const auto finite = [](double v) { return std::isfinite(v) ? formatShortest(v) : std::string(); };
    text += std::string(kPoseNames[d.coordinate]) + "," + (d.coordinate >= 3 ? "rad" : "m") + "," +
            formatShortest(d.min) + "," + formatShortest(d.max) + "," + d.min_limit + "," + d.max_limit + "," +
            finite(d.max_velocity) + "," + d.velocity_limit + "," + finite(d.max_acceleration) + "," +
            d.acceleration_limit + "," + finite(d.combined_min) + "," + finite(d.combined_max) + "," +
            csvCell(d.combined_min_limit) + "," + csvCell(d.combined_max_limit) + "\n";
  }
  writeTextFileAtomically(text, path);
}

std::string formatShortest(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace stewart
