#pragma once
// JSON and CSV renderings of kinematic results, shared by the job runner, the
// CLI and (later) the GUI so that every front end reports the same fields.
// Naming rule: every dimensional number carries its SI unit in its key
// ("z_m", "roll_rad", "residual_m", "max_leg_velocity_m_per_s").

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "engine/kinematics/envelope.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/workspace.hpp"

namespace stewart {

// {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad", "roll_deg", "pitch_deg", "yaw_deg"}.
nlohmann::json poseToJson(const Pose& pose);

// [x, y, z]; the key that holds it names the unit.
nlohmann::json vec3ToJson(const Vec3& v);

// Row-major 3x3 array.
nlohmann::json mat3ToJson(const Mat3& m);

// One limit violation: kind, the 1-based "leg" (leg kinds), "axis" (serial axes,
// numbered after the legs: 7 and 8 on the 8-DOF simulator) or "coordinate"
// (fixed pose coordinates, by name), value, limit, unit and the message.
nlohmann::json violationToJson(const Model& model, const LimitViolation& violation);

// The IK report of one pose: pose, actuators (null where a leg cannot close),
// unit, reachable, within_limits, violations.
nlohmann::json ikResultToJson(const Model& model, const Pose& pose, const IkResult& result);

// Word used in metric names for one actuator: "leg" (prismatic) or "crank" (rotary).
const char* actuatorNoun(const Model& model);

// Unit suffixes for actuator positions, velocities and accelerations:
// "m", "m_per_s", "m_per_s2" or "rad", "rad_per_s", "rad_per_s2".
std::string actuatorUnitSuffix(const Model& model, int derivative);

// Human-readable unit for a unit suffix ("m_per_s2" -> "m/s^2").
std::string unitFromSuffix(const std::string& suffix);

// Names of the three varied coordinates of a workspace ("x", "y", "z" or "roll", "pitch", "yaw").
std::array<const char*, 3> workspaceAxisNames(WorkspaceResult::Mode mode);

// The key of a workspace measure: "volume_m3", "area_rad2", "length_m", "points" (0-D).
std::string workspaceMeasureKey(const WorkspaceResult& result);

// Flat metrics of a workspace map (see docs/CLI.md) and the unit of each key.
void workspaceMetrics(const WorkspaceResult& result, nlohmann::json& metrics, nlohmann::json& units);

// The motion envelope (engine/kinematics/envelope.hpp) in SI units, one
// object per degree of freedom: {dof, min_<m|rad>, max_<m|rad>,
// min_limited_by, max_limited_by, max_velocity_<u>_per_s, velocity_limited_by,
// max_acceleration_<u>_per_s2, acceleration_limited_by} (null rates where no
// actuator limits them). Shared by `stewart envelope --json` and the job.
nlohmann::json envelopeDofsJson(const MotionEnvelope& envelope);
// Flat metrics of it: <dof>_min_<u>, <dof>_max_<u>, <dof>_max_velocity_<u>_per_s,
// <dof>_max_acceleration_<u>_per_s2, condition_number_at_home.
void envelopeMetrics(const MotionEnvelope& envelope, nlohmann::json& metrics, nlohmann::json& units);
// The CSV of the envelope job: one row per degree of freedom, the keys of
// envelopeDofsJson as columns (units in the header).
void writeEnvelopeCsv(const MotionEnvelope& envelope, const std::filesystem::path& path);

// The grid of a workspace map as JSON: lower/upper bounds and counts per varied axis.
nlohmann::json workspaceGridToJson(const WorkspaceResult& result);

// Writes one CSV row per reachable grid point (the three varied coordinates,
// units in the header). Throws InputError if the file cannot be written.
void writeWorkspaceCsv(const WorkspaceResult& result, const std::filesystem::path& path);

// Shortest round-trip text of a number ("nan" for NaN), for CSV cells.
std::string formatShortest(double value);

// Quotes a CSV cell if it holds a comma, a quote or a newline.
std::string csvCell(const std::string& text);

}  // namespace stewart
