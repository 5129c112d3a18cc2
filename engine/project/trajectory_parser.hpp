#pragma once
// The "trajectories" array of a project file -> TrajectorySpecs (internal to
// engine/project). Only the specification is validated here; source files are
// read when a trajectory is built (engine/trajectory/trajectory_build.hpp).

#include <filesystem>
#include <vector>

#include "engine/model/model.hpp"
#include "engine/project/json_reader.hpp"
#include "engine/trajectory/trajectory_spec.hpp"

namespace stewart::project_detail {

// Validates the trajectories array (unique names, known types and steps);
// relative file paths resolve against base_dir.
std::vector<TrajectorySpec> parseTrajectories(const json& trajectories, const Location& at, const Model& model,
                                              const std::filesystem::path& base_dir);

}  // namespace stewart::project_detail
