#pragma once
// Job specifications as read from a project file's "jobs" array. Later issues
// add simulate, tune, optimise and render kinds to the variant.

#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/kinematics/workspace.hpp"

namespace stewart {

// IK over a list of poses: inline in the project or from a pose table file.
struct IkJobSpec {
  std::vector<double> times;          // s; empty if the poses carry no time
  std::vector<Pose> poses;            // absolute, base frame, SI
  std::filesystem::path source_file;  // pose table it came from, if any
};

struct WorkspaceJobSpec {
  WorkspaceResult::Mode mode = WorkspaceResult::Mode::Position;
  Vec3 fixed = Vec3::Zero();          // rpy [rad] (position mode) or position [m] (orientation mode)
  std::optional<WorkspaceGrid> grid;  // nullopt: automatic bounds
  int samples_per_axis = 41;          // for automatic bounds
};

// Builds one of the project's trajectories, checks it against the limits and
// writes its poses and actuator values.
struct TrajectoryJobSpec {
  std::string trajectory;  // name in the project's "trajectories"
  int max_reports = 8;     // violation intervals reported per kind and actuator
};

struct JobSpec {
  std::string name;  // unique within the project
  std::string kind;  // "ik", "workspace", "trajectory"
  std::variant<IkJobSpec, WorkspaceJobSpec, TrajectoryJobSpec> spec;
};

}  // namespace stewart
