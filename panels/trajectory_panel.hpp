#pragma once
// Trajectory panel: one of the project's trajectories with its source,
// conditioning steps and joint plan, its numbers edited in the document in
// place (undoable), built and limit-checked in the background, with plots of
// the pose and the actuator values over time and the limit violations, each
// of which jumps the timeline to its time.

#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "app/workbench/background_job.hpp"
#include "engine/core/pose.hpp"
#include "panels/plot_widget.hpp"

namespace stewart {
struct TrajectorySpec;
struct Project;
struct Model;
}  // namespace stewart

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

// What a build job reports back beyond the TrajectoryRun: its error, shown in the panel (the log has it too).
struct TrajectoryBuildFeedback {
  std::string failed_name;  // trajectory whose last build failed
  std::string error;
};

// Per-coordinate copies of a run's poses (the plot widget wants contiguous columns), rebuilt when the run changes.
struct PoseColumns {
  const void* source = nullptr;  // the run's times data the columns were taken from
  std::size_t samples = 0;
  std::array<std::vector<double>, 6> values;  // x y z [m], roll pitch yaw [deg]
};

struct TrajectoryPanelState {
  int selected = 0;    // index into project->trajectories
  int new_step = 0;    // the conditioning step "Add step" appends
  int new_source = 0;  // the source template "New trajectory" starts from
  PlotView position_view, orientation_view, actuator_view, velocity_view;
  const void* plotted = nullptr;  // the run the views were fitted to (a new run fits them again)
  PoseColumns pose_columns;
  std::shared_ptr<TrajectoryBuildFeedback> feedback = std::make_shared<TrajectoryBuildFeedback>();
};

void drawTrajectoryPanel(workbench::AppState& state, TrajectoryPanelState& panel);

// Name of the background job that builds the trajectory: "trajectory <name>".
std::string trajectoryJobName(const std::string& trajectory);

// The unit of a numeric trajectory parameter from its key and the trajectory's
// JSON ("amplitude" of a z sine -> "m", "cutoff" -> "Hz"); empty when unitless.
std::string trajectoryParameterUnit(const std::string& key, const nlohmann::json& trajectory, bool rotary);

// One line of a source: its type and the essentials ("test_signal sine on z").
std::string describeTrajectorySource(const TrajectorySpec& spec);

// Tightest stroke/angle range and velocity limit over the actuators (for a plot's limit lines);
// max <= min and max_velocity 0 mean "not limited".
struct ActuatorRangeLimits {
  double min = 0.0, max = 0.0, max_velocity = 0.0;
};
ActuatorRangeLimits commonActuatorLimits(const Model& model);

// Fits `view` to the series and the limit lines (so a limit outside the data still shows) while it is
// auto-fitting; then leaves it to the user (zoom, pan) until a double-click asks for a fit again.
void fitToDataAndLimits(PlotView& view, std::span<const PlotSeries> series, std::optional<double> low,
                        std::optional<double> high);

// "1.250" or "1.250..1.500" (seconds of a violation interval).
std::string formatRange(double from, double to);

// The work of a build job (also used by tests without a thread): builds and checks `spec`; the finish stores
// state.trajectory_runs[name], shows its motion and logs, or logs the error and puts it into `feedback`.
workbench::JobFinish buildTrajectoryJob(std::shared_ptr<const Project> project, const TrajectorySpec& spec,
                                        long revision, std::shared_ptr<TrajectoryBuildFeedback> feedback,
                                        workbench::JobControl& control);

// Fills `columns` from poses (orientation converted to degrees) unless it already holds them.
void updatePoseColumns(PoseColumns& columns, const std::vector<double>& times, const std::vector<Pose>& poses);

}  // namespace stewart::panels
