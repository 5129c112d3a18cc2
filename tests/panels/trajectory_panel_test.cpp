// The Trajectory panel: its helpers (units, source text, pose columns), the
// build job run without a thread and applied as the GUI would, and the panel
// drawn in a real ImGui context without a renderer (widgets it registers).

#include "panels/trajectory_panel.hpp"

#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <filesystem>

#include "app/workbench/app_state.hpp"
#include "panels/widgets.hpp"
#include "tests/panels/imgui_frames.hpp"
#include "tests/test_support.hpp"

namespace stewart::panels {
namespace {

namespace fs = std::filesystem;

fs::path example() {
  return test::exampleProject("dlr_8dof.json");
}

fs::path freshDir(const std::string& name) {
  return test::freshTestDir("trajectory_panel", name);
}

// Runs the job's work here and applies its finish like BackgroundJobs::poll.
void buildNow(workbench::AppState& state, TrajectoryPanelState& panel, const TrajectorySpec& spec) {
  workbench::JobControl control;
  const workbench::JobFinish finish =
      buildTrajectoryJob(state.document.project(), spec, state.document.compiledRevision(), panel.feedback, control);
  ASSERT_TRUE(finish);
  finish(state);
}

TEST(TrajectoryPanel, UnitsOfTrajectoryParameters) {
  const nlohmann::json pose_signal = {{"axis", "z"}};
  const nlohmann::json actuator_signal = {{"actuator", 1}};
  EXPECT_EQ(trajectoryParameterUnit("amplitude", pose_signal, false), "m");
  EXPECT_EQ(trajectoryParameterUnit("amplitude_deg", pose_signal, false), "deg");
  EXPECT_EQ(trajectoryParameterUnit("height", actuator_signal, true), "rad");
  EXPECT_EQ(trajectoryParameterUnit("height", actuator_signal, false), "m");
  EXPECT_EQ(trajectoryParameterUnit("frequency", pose_signal, false), "Hz");
  EXPECT_EQ(trajectoryParameterUnit("cutoff", pose_signal, false), "Hz");
  EXPECT_EQ(trajectoryParameterUnit("rate", pose_signal, false), "Hz");
  EXPECT_EQ(trajectoryParameterUnit("knot_interval", pose_signal, false), "s");
  EXPECT_EQ(trajectoryParameterUnit("sweep_time", pose_signal, false), "s");
  EXPECT_EQ(trajectoryParameterUnit("speed", pose_signal, false), "m/s");
  EXPECT_EQ(trajectoryParameterUnit("margin", pose_signal, false), "");
  EXPECT_EQ(trajectoryParameterUnit("order", pose_signal, false), "");
}

TEST(TrajectoryPanel, PoseColumnsAreInMetresAndDegreesAndCached) {
  std::vector<double> times = {0.0, 1.0};
  Pose a = Pose::Zero(), b = Pose::Zero();
  b << 0.1, 0.2, 2.0, 0.5 * M_PI, 0.0, -M_PI;
  std::vector<Pose> poses = {a, b};
  PoseColumns columns;
  updatePoseColumns(columns, times, poses);
  ASSERT_EQ(columns.values[0].size(), 2u);
  EXPECT_DOUBLE_EQ(columns.values[2][1], 2.0);
  EXPECT_NEAR(columns.values[3][1], 90.0, 1e-12);
  EXPECT_NEAR(columns.values[5][1], -180.0, 1e-12);
  // Same source: left alone (the panel calls it every frame).
  columns.values[2][1] = -1.0;
  updatePoseColumns(columns, times, poses);
  EXPECT_DOUBLE_EQ(columns.values[2][1], -1.0);
}

TEST(TrajectoryPanel, FormatsViolationIntervals) {
  EXPECT_EQ(formatRange(1.25, 1.5), "1.250..1.500");
  EXPECT_EQ(formatRange(2.0, 2.0), "2.000");
}

TEST(TrajectoryPanel, BuildStoresTheRunShowsItsMotionAndLogs) {
  workbench::AppState state(freshDir("build"));
  ASSERT_TRUE(state.openProject(example()));
  TrajectoryPanelState panel;
  const auto project = state.document.project();
  const TrajectorySpec& spec = findTrajectory(*project, "heave_sine");
  EXPECT_EQ(describeTrajectorySource(spec), "test_signal sine on z, 10 s at 1000 Hz");
  buildNow(state, panel, spec);
  ASSERT_EQ(state.trajectory_runs.count("heave_sine"), 1u);
  const workbench::TrajectoryRun& run = state.trajectory_runs.at("heave_sine");
  EXPECT_EQ(run.revision, state.document.compiledRevision());
  EXPECT_EQ(run.built.trajectory.sampleCount(), 10001);
  EXPECT_TRUE(run.analysis.violations.empty());
  EXPECT_TRUE(run.analysis.summary.withinLimits());
  // Heave +-150 mm about z = 2 m.
  EXPECT_NEAR(run.analysis.maximum[2] - run.analysis.minimum[2], 0.3, 1e-6);
  ASSERT_NE(state.selectedMotion(), nullptr);
  EXPECT_EQ(state.selectedMotion()->name, "trajectory heave_sine");
  EXPECT_EQ(state.selectedMotion()->times.size(), 10001u);
  EXPECT_TRUE(state.log.contains("trajectory heave_sine: 10001 samples, within every limit"));
  EXPECT_TRUE(panel.feedback->error.empty());
}

TEST(TrajectoryPanel, TheChirpReportsItsViolationsFromAbout10point7sAnd12point7s) {
  workbench::AppState state(freshDir("chirp"));
  ASSERT_TRUE(state.openProject(example()));
  TrajectoryPanelState panel;
  buildNow(state, panel, findTrajectory(*state.document.project(), "roll_chirp"));
  const workbench::TrajectoryRun& run = state.trajectory_runs.at("roll_chirp");
  ASSERT_FALSE(run.analysis.violations.empty());
  // As the project's note says: the roll rate passes its 35 deg/s motion limit
  // first, the legs their 0.6 m/s later.
  const TrajectoryViolation& first = run.analysis.violations.front();
  EXPECT_EQ(first.kind, TrajectoryViolation::Kind::PoseVelocity);
  EXPECT_EQ(first.actuator, kRoll);
  EXPECT_NEAR(first.time, 10.69, 0.05);
  const auto leg =
      std::find_if(run.analysis.violations.begin(), run.analysis.violations.end(),
                   [](const TrajectoryViolation& v) { return v.kind == TrajectoryViolation::Kind::Velocity; });
  ASSERT_NE(leg, run.analysis.violations.end());
  EXPECT_NEAR(leg->time, 12.73, 0.05);
  EXPECT_FALSE(run.analysis.summary.withinLimits());
}

TEST(TrajectoryPanel, AFailedBuildIsLoggedAndKeptForThePanel) {
  workbench::AppState state(freshDir("failed"));
  ASSERT_TRUE(state.openProject(example()));
  TrajectoryPanelState panel;
  TrajectorySpec spec;
  spec.name = "broken";
  spec.type = "pose_trace";
  spec.source = PoseTraceSourceSpec{"/no/such/trace.csv", {}};
  buildNow(state, panel, spec);
  EXPECT_EQ(state.trajectory_runs.count("broken"), 0u);
  EXPECT_EQ(panel.feedback->failed_name, "broken");
  EXPECT_NE(panel.feedback->error.find("/no/such/trace.csv"), std::string::npos) << panel.feedback->error;
  EXPECT_EQ(state.log.count(workbench::LogLevel::Error), 1);
  EXPECT_TRUE(state.log.contains("trajectory broken: "));
}

TEST(TrajectoryPanel, BuildRunsAsANamedBackgroundJob) {
  workbench::AppState state(freshDir("job"));
  ASSERT_TRUE(state.openProject(example()));
  EXPECT_EQ(trajectoryJobName("leg1_step"), "trajectory leg1_step");
  TrajectoryPanelState panel;
  const auto project = state.document.project();
  const TrajectorySpec spec = findTrajectory(*project, "leg1_step");
  state.jobs.start(trajectoryJobName(spec.name), [project, spec, feedback = panel.feedback](workbench::JobControl& c) {
    return buildTrajectoryJob(project, spec, 0, feedback, c);
  });
  state.jobs.waitAll();
  EXPECT_EQ(state.jobs.poll(state), 1);
  ASSERT_EQ(state.trajectory_runs.count("leg1_step"), 1u);
  EXPECT_EQ(state.trajectory_runs.at("leg1_step").built.trajectory.sampleCount(), 3001);
}

TEST(TrajectoryPanel, PlotsFitTheLimitLinesTooUntilTheUserZooms) {
  const std::vector<double> x = {0.0, 1.0, 2.0}, y = {2.0, 2.2, 2.1};
  const std::vector<PlotSeries> series = {{"leg 1", x, y}};
  PlotView view;
  fitToDataAndLimits(view, series, 1.8, 2.5);
  EXPECT_FALSE(view.auto_fit);  // fitted once; zoom and pan are the user's from here
  EXPECT_LT(view.y_min, 1.8);
  EXPECT_GT(view.y_max, 2.5);
  EXPECT_NEAR(view.y_max - 2.5, 1.8 - view.y_min, 1e-12);  // the same margin on both sides
  view.y_min = 2.0;                                        // "zoomed"
  fitToDataAndLimits(view, series, 1.8, 2.5);
  EXPECT_DOUBLE_EQ(view.y_min, 2.0);
  // Limits inside the data change nothing: the data's own fit.
  PlotView inner;
  fitToDataAndLimits(inner, series, 2.05, 2.15);
  const PlotView data = fitView(series);
  EXPECT_DOUBLE_EQ(inner.y_min, data.y_min);
  EXPECT_DOUBLE_EQ(inner.y_max, data.y_max);
}

TEST(TrajectoryPanel, CommonLimitsAreTheTightest) {
  Model model;
  model.actuator_limits = {{1.0, 2.0, 0.5, 0, 0}, {1.1, 2.2, 0.4, 0, 0}, {0, 0, 0, 0, 0}};
  const ActuatorRangeLimits l = commonActuatorLimits(model);
  EXPECT_DOUBLE_EQ(l.min, 1.1);
  EXPECT_DOUBLE_EQ(l.max, 2.0);
  EXPECT_DOUBLE_EQ(l.max_velocity, 0.4);
}

// The panel in ImGui frames without a renderer.
class TrajectoryPanelFrames : public ::testing::Test {
 protected:
  void frame(workbench::AppState& state, TrajectoryPanelState& panel) {
    frames_.frame("Trajectory", [&] { drawTrajectoryPanel(state, panel); });
  }
  void click(workbench::AppState& state, TrajectoryPanelState& panel, const std::string& name) {
    widgetRegistry().beginFrame();
    frames_.click("Trajectory", name, [&] { drawTrajectoryPanel(state, panel); });
    state.applyQueued();
  }
  ImGuiFrames frames_;
};

TEST_F(TrajectoryPanelFrames, AViolationOrAPlotClickMovesTheTimelineOnThisTrajectory) {
  workbench::AppState state(freshDir("clicks"));
  ASSERT_TRUE(state.openProject(example()));
  TrajectoryPanelState panel;
  panel.selected = 1;  // roll_chirp
  buildNow(state, panel, findTrajectory(*state.document.project(), "roll_chirp"));
  // Another motion in front: the clicks bring the chirp back.
  workbench::Motion other;
  other.name = "other";
  other.times = {0.0, 1.0};
  other.poses = {Pose::Zero(), Pose::Zero()};
  state.showMotion(other);
  for (int i = 0; i < 3; ++i) frame(state, panel);
  click(state, panel, "Trajectory/violation 1");
  ASSERT_NE(state.selectedMotion(), nullptr);
  EXPECT_EQ(state.selectedMotion()->name, "trajectory roll_chirp");
  EXPECT_DOUBLE_EQ(state.timeline.time, state.trajectory_runs.at("roll_chirp").analysis.violations.front().time);
  EXPECT_FALSE(state.timeline.playing);
  state.selected_motion = 1;
  frame(state, panel);
  click(state, panel, "Trajectory/plot actuator velocities");
  EXPECT_EQ(state.selectedMotion()->name, "trajectory roll_chirp");
  // The middle of the 0..20 s plot (the axes' margins shift it a little).
  EXPECT_GT(state.timeline.time, 7.0);
  EXPECT_LT(state.timeline.time, 13.0);
}

TEST_F(TrajectoryPanelFrames, DrawsTheBuiltChirpWithItsViolationsAndPlots) {
  workbench::AppState state(freshDir("frames"));
  ASSERT_TRUE(state.openProject(example()));
  TrajectoryPanelState panel;
  panel.selected = 1;  // roll_chirp
  buildNow(state, panel, findTrajectory(*state.document.project(), "roll_chirp"));
  for (int i = 0; i < 3; ++i) frame(state, panel);
  widgetRegistry().beginFrame();  // the last frame becomes what find() reads
  EXPECT_TRUE(widgetRegistry().find("Trajectory/Build"));
  EXPECT_TRUE(widgetRegistry().find("Trajectory/trajectory"));
  EXPECT_TRUE(widgetRegistry().find("Trajectory/violation 1"));
  EXPECT_EQ(state.queuedCount(), 0u);  // drawing alone changes nothing
  // The pose columns follow the run (orientation in degrees: the chirp's +-5 deg roll).
  ASSERT_EQ(panel.pose_columns.values[3].size(), 20001u);
  const auto [lo, hi] = std::minmax_element(panel.pose_columns.values[3].begin(), panel.pose_columns.values[3].end());
  EXPECT_NEAR(*hi, 5.0, 1e-3);
  EXPECT_NEAR(*lo, -5.0, 1e-3);
}

TEST_F(TrajectoryPanelFrames, ParametersAreDocumentFieldsNamedByTheirPointer) {
  workbench::AppState state(freshDir("parameters"));
  ASSERT_TRUE(state.openProject(example()));
  TrajectoryPanelState panel;
  for (int i = 0; i < 2; ++i) frame(state, panel);
  // Open the collapsed "Parameters" header by clicking it.
  widgetRegistry().beginFrame();
  const auto header = widgetRegistry().find("Trajectory/Parameters");
  ASSERT_TRUE(header);
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = header->centre();
  frame(state, panel);
  io.MouseDown[0] = true;
  frame(state, panel);
  io.MouseDown[0] = false;
  frame(state, panel);
  frame(state, panel);
  widgetRegistry().beginFrame();
  EXPECT_TRUE(widgetRegistry().find("Trajectory/trajectories.0.amplitude"));
  EXPECT_TRUE(widgetRegistry().find("Trajectory/trajectories.0.frequency"));
}

}  // namespace
}  // namespace stewart::panels
