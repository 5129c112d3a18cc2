#include "panels/optimisation_panel.hpp"

#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "app/workbench/app_state.hpp"
#include "engine/project/project.hpp"
#include "panels/widgets.hpp"
#include "tests/panels/imgui_frames.hpp"
#include "tests/test_support.hpp"

namespace stewart::panels {
namespace {

std::filesystem::path projectFile(const std::string& name) {
  return std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / (name + ".json");
}

TEST(OptimisationHelpers, OnlyHexapodsWithSerialAxesAreSupported) {
  EXPECT_EQ(optimisationUnsupportedReason(loadProject(projectFile("dlr_8dof")).model), "");
  const std::string organ = optimisationUnsupportedReason(loadProject(projectFile("organ_breathing")).model);
  EXPECT_NE(organ.find("Only hexapods with serial axes"), std::string::npos) << organ;
  EXPECT_NE(organ.find("rss6"), std::string::npos) << organ;
  const std::string lift = optimisationUnsupportedReason(loadProject(projectFile("stewart_lift")).model);
  EXPECT_NE(lift.find("rss3_lift"), std::string::npos) << lift;
}

TEST(OptimisationHelpers, ObjectivesAreTheAxesThenTheLoadCases) {
  const Project dlr = loadProject(projectFile("dlr_8dof"));
  EXPECT_EQ(optimisationObjectives(dlr),
            (std::vector<std::string>{"axis7", "axis8", "load:turntable_bearing_tilt", "load:turntable_bearing_axial",
                                      "load:roll_bearing_radial", "load:roll_bearing_tilt"}));
  // Every one parses.
  for (const std::string& o : optimisationObjectives(dlr))
    EXPECT_EQ(parseWorstCaseObjective(dlr.model, dlr.load_cases, o, "objective").label(), o);
}

TEST(OptimisationHelpers, DefaultsComeFromTheOptimizeJobOfTheObjective) {
  const Project dlr = loadProject(projectFile("dlr_8dof"));
  OptimisationPanelState panel;
  applyOptimiseDefaults(dlr, "axis8", panel);
  EXPECT_EQ(panel.defaults_from, "worst_case_axis8");
  EXPECT_EQ(panel.control_points, 30);
  EXPECT_DOUBLE_EQ(panel.t_end, 3.0);
  EXPECT_EQ(panel.starts, 3);
  EXPECT_TRUE(panel.maximise_plus);
  EXPECT_TRUE(panel.maximise_minus);
  EXPECT_TRUE(panel.limit_leg_forces);  // the job's (default) setting
  applyOptimiseDefaults(dlr, "load:roll_bearing_tilt", panel);
  EXPECT_EQ(panel.defaults_from, "load_roll_bearing_tilt");
  EXPECT_DOUBLE_EQ(panel.t_end, 5.0);
  EXPECT_EQ(panel.starts, 2);
  // No job for it: the solver's defaults.
  applyOptimiseDefaults(dlr, "load:nothing", panel);
  EXPECT_EQ(panel.defaults_from, "");
  const WorstCaseOptions defaults;
  EXPECT_EQ(panel.control_points, defaults.control_points);
  EXPECT_DOUBLE_EQ(panel.t_end, defaults.t_end);
  EXPECT_EQ(panel.starts, defaults.starts);
}

TEST(OptimisationHelpers, OptionsTakeThePanelsSettings) {
  OptimisationPanelState panel;
  panel.base.peak_times = {0.5, 1.5, 3.0};
  panel.base.move_hexapod = false;
  panel.control_points = 12;
  panel.t_end = 2.0;
  panel.starts = 2;
  panel.seed = 7;
  panel.maximise_plus = false;
  panel.maximise_minus = true;
  panel.limit_leg_forces = false;
  const WorstCaseOptions o = optimisationOptions(panel);
  EXPECT_FALSE(o.limit_leg_forces);
  EXPECT_EQ(o.control_points, 12);
  EXPECT_DOUBLE_EQ(o.t_end, 2.0);
  EXPECT_EQ(o.starts, 2);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.signs, std::vector<int>{-1});
  EXPECT_FALSE(o.move_hexapod);                              // kept from the job
  EXPECT_EQ(o.peak_times, (std::vector<double>{0.5, 1.5}));  // 3 s is past t_end
  panel.maximise_plus = true;
  panel.starts = 1;
  const WorstCaseOptions both = optimisationOptions(panel);
  EXPECT_EQ(both.signs, (std::vector<int>{1, -1}));
  EXPECT_EQ(both.peak_times, std::vector<double>{0.5});  // one per start at most
}

TEST(OptimisationHelpers, RatioToTheStaticEstimate) {
  WorstCaseResult r;
  r.static_estimate.applies = true;
  r.static_estimate.value = 200.0;
  r.runs.resize(2);
  r.runs[0].peak_value = 500.0;
  r.runs[1].peak_value = -300.0;
  r.signs.resize(3);
  r.signs[0].best_run = 0;
  r.signs[1].best_run = 1;
  r.signs[2].best_run = -1;
  EXPECT_DOUBLE_EQ(staticRatio(r, 0), 2.5);
  EXPECT_DOUBLE_EQ(staticRatio(r, 1), 1.5);
  EXPECT_TRUE(std::isnan(staticRatio(r, 2)));  // no feasible run
  EXPECT_TRUE(std::isnan(staticRatio(r, 3)));
  r.static_estimate.applies = false;  // a load case: no static estimate
  EXPECT_TRUE(std::isnan(staticRatio(r, 0)));
}

class OptimisationPanelTest : public ::testing::Test {
 protected:
  void SetUp() override { state_ = std::make_unique<workbench::AppState>(state_dir_.path()); }
  void TearDown() override { state_.reset(); }

  void frame() {
    frames_.frame("Optimisation", [&] { drawOptimisationPanel(*state_, panel_); });
    state_->applyQueued();
  }

  // Hover, press and release on a named widget of the last frame.
  void click(const std::string& name) {
    frames_.click("Optimisation", name, [&] { drawOptimisationPanel(*state_, panel_); });
    state_->applyQueued();
  }

  ImGuiFrames frames_{{700, 900}};
  // The state folder, one per test and process (it was named by gtest's
  // random seed, the start time in milliseconds, which two parallel ctest
  // processes can share); removed with everything in it after the test.
  test::TempDir state_dir_;
  std::unique_ptr<workbench::AppState> state_;
  OptimisationPanelState panel_;
};

TEST_F(OptimisationPanelTest, SaysSoForAFamilyWithoutSerialAxes) {
  ASSERT_TRUE(state_->openProject(projectFile("organ_breathing")));
  frame();
  frame();
  EXPECT_FALSE(widgetRegistry().find("Optimisation/Optimise"));
}

TEST_F(OptimisationPanelTest, ShortRunStoresTheResultAndBothMotions) {
  ASSERT_TRUE(state_->openProject(projectFile("dlr_8dof")));
  frame();
  frame();
  // Defaults of the first objective's job (worst_case_axis7), then a short run.
  EXPECT_EQ(panel_.defaults_from, "worst_case_axis7");
  EXPECT_DOUBLE_EQ(panel_.t_end, 5.0);
  for (const char* name : {"Optimisation/objective", "Optimisation/N", "Optimisation/t_end", "Optimisation/starts",
                           "Optimisation/seed", "Optimisation/maximise +", "Optimisation/maximise -"})
    EXPECT_TRUE(widgetRegistry().find(name)) << name;
  panel_.control_points = 10;
  panel_.t_end = 2.0;
  panel_.starts = 1;
  click("Optimisation/Optimise");
  ASSERT_EQ(state_->jobs.running().size(), 1u);
  EXPECT_EQ(state_->jobs.running()[0].name, "optimisation axis7");
  state_->jobs.waitAll();
  state_->jobs.poll(*state_);
  // The registry reads the last complete frame, and tables settle their column widths over the first frames.
  for (int k = 0; k < 4; ++k) frame();
  ASSERT_TRUE(state_->optimisation);
  const workbench::OptimisationRun& run = *state_->optimisation;
  EXPECT_EQ(run.objective, "axis7");
  EXPECT_EQ(run.revision, state_->document.compiledRevision());
  EXPECT_EQ(run.result.options.control_points, 10);
  ASSERT_EQ(run.result.signs.size(), 2u);
  EXPECT_EQ(run.result.runs.size(), 2u);
  // The worst case exceeds the static estimate alpha I + M_L (paper 000's point).
  ASSERT_GE(run.result.signs[0].best_run, 0);
  EXPECT_GT(run.result.runs[run.result.signs[0].best_run].peak_value, run.result.static_estimate.value);
  EXPECT_GT(staticRatio(run.result, 0), 1.0);
  ASSERT_EQ(state_->motions.size(), 2u);
  EXPECT_EQ(state_->motions[0].name, "worst case axis7 +");
  EXPECT_EQ(state_->motions[1].name, "worst case axis7 -");
  EXPECT_DOUBLE_EQ(state_->motions[0].endTime(), 2.0);
  // "Play +" selects the + motion and plays it; the plots follow that sign.
  panel_.result_sign = 1;
  click("Optimisation/Play +");
  ASSERT_NE(state_->selectedMotion(), nullptr);
  EXPECT_EQ(state_->selectedMotion()->name, "worst case axis7 +");
  EXPECT_TRUE(state_->timeline.playing);
  EXPECT_EQ(panel_.result_sign, 0);
  EXPECT_EQ(state_->log.count(workbench::LogLevel::Error), 0);
}

// Issue 14, case 13: the state folder belongs to this test in this process
// (its name holds the pid and the test's name), not to whichever test started
// in the same millisecond.
TEST_F(OptimisationPanelTest, Issue14Case13_EachTestHasAStateFolderOfItsOwn) {
  const std::string folder = state_dir_.path().filename().string();
  EXPECT_NE(folder.find(std::to_string(::getpid())), std::string::npos) << folder;
  EXPECT_NE(folder.find("OptimisationPanelTest_Issue14Case13_EachTestHasAStateFolderOfItsOwn"), std::string::npos)
      << folder;
  EXPECT_TRUE(std::filesystem::is_directory(state_dir_.path()));
}

}  // namespace
}  // namespace stewart::panels
