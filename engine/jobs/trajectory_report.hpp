#pragma once
// JSON and CSV renderings of a built and checked trajectory, shared by the
// `trajectory` job, the `stewart trajectory` command and (later) the GUI.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "engine/model/model.hpp"
#include "engine/trajectory/trajectory_build.hpp"
#include "engine/trajectory/trajectory_spec.hpp"

namespace stewart {

// Unit suffix of a violation kind's value and margin: the actuator's position,
// velocity or acceleration suffix, "rad" for cones, "samples" for unreachable.
std::string violationUnitSuffix(const Model& model, TrajectoryViolation::Kind kind);

// The summary printed by `stewart trajectory` (see docs/CLI.md): name, type,
// origin, notes, samples, duration_s, rate_hz, range per pose axis (m and deg),
// actuator ranges and peak rates, and the limit check (within_limits, worst
// margin per kind with time and actuator, the reported violations).
nlohmann::json trajectorySummaryJson(const Model& model, const TrajectorySpec& spec, const BuiltTrajectory& built,
                                     const TrajectoryAnalysis& analysis);

// Flat metrics of the same (keys end in a unit suffix) and the unit of each key.
void trajectoryMetrics(const Model& model, const BuiltTrajectory& built, const TrajectoryAnalysis& analysis,
                       nlohmann::json& metrics, nlohmann::json& units);

// One row per sample: t_s, x_m, y_m, z_m, roll_rad, pitch_rad, yaw_rad, then
// q<i>, qd<i>, qdd<i> per actuator with unit suffixes (the IK job's columns, so
// the file reads back as a pose table). Written through a temporary file and a
// rename. Throws InputError if it cannot be written.
void writeTrajectoryCsv(const Model& model, const BuiltTrajectory& built, const TrajectoryAnalysis& analysis,
                        const std::filesystem::path& path);

}  // namespace stewart
