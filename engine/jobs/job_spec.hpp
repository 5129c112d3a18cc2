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

// Renders one of the project's trajectories to an MP4 video or PNG frames
// (run by the app layer: the engine has no renderer, see registerJobRunner).
struct RenderJobSpec {
  std::string trajectory;          // name in the project's "trajectories"
  std::string file;                // output in the results folder: "<name>.mp4", "<name>.png" or a folder for frames
  int width = 1280, height = 720;  // pixels
  int fps = 30;
  std::string camera = "isometric";  // a preset or one of the project's cameras
  std::optional<double> from, to;    // s: the time window; default the whole trajectory
  std::string colouring = "worst";   // "position", "velocity", "worst", "none"
  double trail = 2.0;                // s of point-of-interest path behind the platform
};

struct JobSpec {
  std::string name;  // unique within the project
  std::string kind;  // "ik", "workspace", "trajectory", "render"
  std::variant<IkJobSpec, WorkspaceJobSpec, TrajectoryJobSpec, RenderJobSpec> spec;
};

}  // namespace stewart
