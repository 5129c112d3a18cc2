#pragma once
// A named trajectory of a project file: one source (where the motion comes
// from), conditioning steps applied in order, and optionally the paper 001
// joint-space planner. The project parser fills these; buildTrajectory
// (trajectory_build.hpp) turns one into sampled poses. Files are named here but
// read only when the trajectory is built, so a project loads quickly and a
// recording that is absent only matters to the jobs that use it.

#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/trajectory/breathing_model.hpp"
#include "engine/trajectory/lift_profile.hpp"
#include "engine/trajectory/marker_csv.hpp"
#include "engine/trajectory/marker_pose.hpp"
#include "engine/trajectory/pose_trace.hpp"
#include "engine/trajectory/surrogate.hpp"
#include "engine/trajectory/test_signals.hpp"

namespace stewart {

// Lujan breathing model; options.centre is the model's home pose.
struct BreathingSourceSpec {
  BreathingModelOptions options;
};

// Motion-capture markers (plain/Vicon CSV or C3D) through the paper 001 method.
struct MarkerSourceSpec {
  enum class Format { Auto, Csv, C3d };  // Auto: by extension (.c3d), else CSV
  std::filesystem::path file;            // absolute or relative to the working directory
  Format format = Format::Auto;
  MarkerCsvOptions csv;    // rate_hz and length_unit for plain CSV
  double rate_hz = 0.0;    // C3D: 0 = as in the file, else must agree
  MarkerPoseOptions pose;  // markers, gaps, scale, rotation, offset; centre = home
};

struct PoseTraceSourceSpec {
  std::filesystem::path file;
  PoseTraceOptions options;  // centre = home
};

struct SurrogateSourceSpec {
  std::filesystem::path file;
  SurrogateOptions options;  // centre = home
};

// A lift profile (general form or one of paper 002's tests), heights above the home height.
struct LiftProfileSourceSpec {
  LiftProfile profile;
  double rate_hz = 1000.0;
  bool loaded = false;  // paper 002 tests 3-6 carry the test payload (dynamics)
  // Set for a "lift_test" source: which of paper 002's runs this is (0 = not one).
  int paper002_test = 0;         // 1..6
  int paper002_speed_index = 0;  // 1..3 for V1..V3
  double paper002_speed = 0.0;   // m/s
};

// A test signal on one pose coordinate (around home) or on one actuator
// (around its home value; the poses then come from forward kinematics).
struct TestSignalSourceSpec {
  enum class Target { PoseAxis, Actuator };
  TestSignal signal;
  SignalSampling sampling;
  Target target = Target::PoseAxis;
  int index = kZ;  // pose index kX..kYaw, or 0-based actuator
};

using TrajectorySource = std::variant<BreathingSourceSpec, MarkerSourceSpec, PoseTraceSourceSpec, SurrogateSourceSpec,
                                      LiftProfileSourceSpec, TestSignalSourceSpec>;

// Conditioning steps (engine/trajectory/conditioning.hpp); centres are the home pose.
struct ResampleStep {
  double rate_hz = 100.0;
};
struct LowPassStep {
  double cutoff_hz = 1.0;
  int order = 2;
};
struct RemoveMeanStep {};   // mean -> home pose
struct RemoveTrendStep {};  // drift removed, mean kept
struct CropStep {
  double begin = 0.0;  // s
  double end = 0.0;    // s
  bool rebase_time = true;
};
struct ScaleToFitStep {
  double margin = 0.05;  // must fit at scale * (1 + margin)
};
using ConditioningStep =
    std::variant<ResampleStep, LowPassStep, RemoveMeanStep, RemoveTrendStep, CropStep, ScaleToFitStep>;

// Paper 001's planner: IK at knots every knot_interval, clamped cubic segments
// per actuator, sampled at rate_hz; the poses are then FK of the planned values.
struct JointPlanSpec {
  double knot_interval = 0.1;  // s
  double rate_hz = 1000.0;
};

struct TrajectorySpec {
  std::string name;  // unique within the project
  std::string type;  // as in the file: "breathing_model", "markers", ...
  TrajectorySource source;
  std::vector<ConditioningStep> conditioning;
  std::optional<JointPlanSpec> joint_plan;
  // The source file may be absent ("if_missing": "skip"): jobs using the
  // trajectory then report "skipped" instead of failing the run.
  bool skip_if_missing = false;
  // Where the trajectory is defined: the project file and the trajectory's
  // JSON pointer ("/trajectories/1"), so that errors found only while it is
  // built (a conditioning step that does not fit the data) name the field.
  // Empty for a specification made in code.
  std::string defined_in = {};
  std::string pointer = {};
};

// The file a trajectory's source reads, or an empty path for generated sources.
const std::filesystem::path& trajectorySourceFile(const TrajectorySpec& spec);

// Short text of a conditioning step, e.g. "low_pass 2 Hz order 4".
std::string describeConditioningStep(const ConditioningStep& step);

}  // namespace stewart
