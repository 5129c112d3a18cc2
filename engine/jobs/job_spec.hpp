#pragma once
// Job specifications as read from a project file's "jobs" array. Later issues
// add simulate, tune, optimise and render kinds to the variant.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/control/servo_drive.hpp"
#include "engine/core/pose.hpp"
#include "engine/kinematics/workspace.hpp"
#include "engine/model/model.hpp"
#include "engine/optimization/worst_case.hpp"
#include "engine/simulation/simulate.hpp"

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

// The motion envelope about home per degree of freedom
// (engine/kinematics/envelope.hpp); no settings.
struct EnvelopeJobSpec {
  bool mechanical = false;  // the mechanism alone, the motion limits set aside
};

// Builds one of the project's trajectories, checks it against the limits and
// writes its poses and actuator values.
struct TrajectoryJobSpec {
  std::string trajectory;  // name in the project's "trajectories"
  int max_reports = 8;     // violation intervals reported per kind and actuator
};

// Renders one of the project's trajectories to an MP4 video or PNG frames
// (run by the app layer: the engine has no renderer, see registerJobRunner).
// Render jobs draw with this many samples per pixel (the frame size limit depends on it).
inline constexpr int kRenderJobMsaa = 4;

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

// Simulates following one of the project's trajectories (Bullet, PID,
// actuator models) and reports tracking and effort metrics.
struct SimulateJobSpec {
  std::string trajectory;                   // name in the project's "trajectories"
  SimulationOptions options;                // step, gains, feed-forward, drift tolerance
  std::optional<RigidBodyInertia> payload;  // replaces the model's payload for this run
  double metrics_from = 0.0;                // s: metrics skip the start-up before this time
  double csv_rate_hz = 100.0;               // rows per second in the time-series CSV (0 = every step)
  // R^2 of x, y, z that the run is compared with (paper 001: Patel et al.'s 0.69, 0.49, 0.14).
  std::optional<std::array<double, 3>> reference_r_squared;
  // With a plant that differs from the model (options.plant), also run the
  // ideal plant and report its tracking beside.
  bool compare_ideal = true;
};

// Paper 002's experiment on the lift: its lift_test trajectories simulated one
// by one, loaded ones with the test payload, and the indices laid out like the
// paper's Tables 2-7.
struct LiftStudyJobSpec {
  std::vector<std::string> trajectories;  // lift_test trajectories; empty = all of the project's
  RigidBodyInertia test_payload;          // the paper's 40.3 kg (com from the model's payload unless given)
  SimulationOptions options;
  double csv_rate_hz = 100.0;  // rows per second of each run's time-series CSV
};

// PID tuning of one actuator: the starting gains and any named gain sets to
// compare, relay feedback with Ziegler-Nichols, optimisation of a weighted
// ISE on a trajectory; every set evaluated side by side (step, frequency
// response, tracking of the trajectory).
struct TuneJobSpec {
  struct GainSet {
    std::string name;
    PidGains gains;
  };
  std::string trajectory;        // the trajectory the ISE is measured on
  int actuator = 0;              // 0-based actuator for step, frequency and relay experiments
  SimulationOptions options;     // step, drift tolerance, control (the starting gains: control.gains[0])
  std::vector<GainSet> compare;  // extra sets shown beside the tuned ones (paper 001's 500/0.1/50, ...)
  bool relay = true;             // run relay feedback + Ziegler-Nichols
  bool optimise = true;          // run the ISE optimisation
  int max_evaluations = 30;      // of the optimisation
  double window = 10.0;          // s of the trajectory simulated per evaluation (0 = all)
};

// Paper 000's worst case: the motion of all motors that maximises one serial
// axis's torque or one load case (engine/optimization/worst_case.hpp), both
// signs, K starts each.
struct OptimizeJobSpec {
  std::string objective;        // as written: "axis7", "axis8" or "load:NAME"
  WorstCaseObjective resolved;  // the axis, or a copy of the project's load case
  WorstCaseOptions options;
  // An axis objective: each sign's best motion followed in the Bullet
  // simulation with all eight motors (tables.simulation).
  bool simulate = true;
  // The legs' electric cylinders, for the motor side of each sign's best
  // motion (cylinderDuty of engine/control/servo_drive.hpp); none: not sized.
  std::optional<ElectricCylinderParams> leg_drive;
};

struct JobSpec {
  std::string name;  // unique within the project
  // "ik", "workspace", "envelope", "trajectory", "render", "simulate", "lift_study", "tune", "optimize"
  std::string kind;
  std::variant<IkJobSpec, WorkspaceJobSpec, EnvelopeJobSpec, TrajectoryJobSpec, RenderJobSpec, SimulateJobSpec,
               LiftStudyJobSpec, TuneJobSpec, OptimizeJobSpec>
      spec;
};

}  // namespace stewart
