#pragma once
// Helpers shared by the simulation tests: an example project and the first
// seconds of one of its trajectories.

#include <filesystem>
#include <string>

#include "engine/project/project.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart::test {

inline Project loadExampleProject(const std::string& name) {
  return loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / (name + ".json"));
}

// The first `seconds` of a project trajectory.
inline PoseTrajectory projectTrajectory(const Project& project, const std::string& name, double seconds) {
  PoseTrajectory t = buildTrajectory(project.model, findTrajectory(project, name)).trajectory;
  int keep = 0;
  while (keep < t.sampleCount() && t.times[keep] - t.times.front() <= seconds + 1e-9) ++keep;
  t.times.resize(keep);
  t.poses.resize(keep);
  return t;
}

}  // namespace stewart::test
