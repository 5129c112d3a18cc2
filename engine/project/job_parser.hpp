#pragma once
// The "jobs" array of a project file -> JobSpecs (internal to engine/project).
// Each job kind has its own parse function, registered in job_parser.cpp.

#include <filesystem>
#include <vector>

#include "engine/jobs/job_spec.hpp"
#include "engine/model/model.hpp"
#include "engine/optimization/load_case.hpp"
#include "engine/project/json_reader.hpp"
#include "engine/scene/scene.hpp"
#include "engine/trajectory/trajectory_spec.hpp"

namespace stewart::project_detail {

// Validates the jobs array (unique names, known kinds) against the compiled
// model, the project's trajectories, cameras and load cases; relative file
// paths resolve against base_dir.
std::vector<JobSpec> parseJobs(const json& jobs, const Location& at, const Model& model,
                               const std::vector<TrajectorySpec>& trajectories, const std::vector<Camera>& cameras,
                               const std::vector<LoadCase>& load_cases, const std::filesystem::path& base_dir);

}  // namespace stewart::project_detail
