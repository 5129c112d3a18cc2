#include "panels/tuning_panel.hpp"

#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <variant>

#include "app/workbench/app_state.hpp"
#include "engine/jobs/run.hpp"
#include "engine/project/project.hpp"
#include "panels/widgets.hpp"
#include "tests/panels/imgui_frames.hpp"
#include "tests/test_support.hpp"

namespace stewart::panels {
namespace {

std::filesystem::path projectFile(const std::string& name) {
  return std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / (name + ".json");
}

TEST(TuningHelpers, GainListsExpandToOnePerActuator) {
  const Project project = loadProject(projectFile("dlr_8dof"));
  const Model& model = project.model;
  const std::vector<PidGains> defaults = defaultGains(model);
  EXPECT_TRUE(sameGains(gainsPerActuator(model, {}), defaults));
  PidGains one;
  one.kp = 1e6;
  one.ki = 10.0;
  one.kd = 2e4;
  const std::vector<PidGains> all = gainsPerActuator(model, {one});
  ASSERT_EQ(all.size(), 6u);
  for (const PidGains& g : all) EXPECT_EQ(g.kp, 1e6);
  std::vector<PidGains> six(6, one);
  six[3].kd = 7.0;
  EXPECT_TRUE(sameGains(gainsPerActuator(model, six), six));
  EXPECT_FALSE(sameGains(six, all));
  EXPECT_FALSE(sameGains(six, {one}));
}

TEST(TuningHelpers, InitialGainsComeFromTheTuneJobElseTheDefaults) {
  // The DLR hexapod has no tune job; a simulate job that sets gains gives
  // them for every leg.
  const Project dlr = loadProject(projectFile("dlr_8dof"));
  Project with_gains = dlr;
  PidGains set;
  set.kp = 6.3e6;
  for (JobSpec& job : with_gains.jobs)
    if (auto* simulate = std::get_if<SimulateJobSpec>(&job.spec); simulate && job.name == "heave_sine_on_the_machine")
      simulate->options.control.gains = {set};
  std::string source;
  int actuator = -1;
  const std::vector<PidGains> dlr_gains = initialGains(with_gains, &source, &actuator);
  ASSERT_EQ(dlr_gains.size(), 6u);
  for (const PidGains& g : dlr_gains) EXPECT_DOUBLE_EQ(g.kp, 6.3e6);
  EXPECT_EQ(source, "simulate job 'heave_sine_on_the_machine'");
  EXPECT_EQ(actuator, 0);
  // The example itself sets none: its simulate jobs use the defaults.
  EXPECT_TRUE(sameGains(initialGains(dlr, &source), defaultGains(dlr.model)));
  // A project without any job that sets gains starts from defaultGains.
  Project bare = dlr;
  bare.jobs.clear();
  EXPECT_TRUE(sameGains(initialGains(bare, &source), defaultGains(bare.model)));
  EXPECT_NE(source.find("defaultGains"), std::string::npos) << source;
  // The organ's tune job starts its crank from the paper's 500 / 0.1 / 50 for every crank.
  const Project organ = loadProject(projectFile("organ_breathing"));
  const TuneJobSpec* tune = nullptr;
  for (const JobSpec& job : organ.jobs)
    if (!tune) tune = std::get_if<TuneJobSpec>(&job.spec);
  ASSERT_NE(tune, nullptr);
  const std::vector<PidGains> organ_gains = initialGains(organ, &source, &actuator);
  ASSERT_EQ(organ_gains.size(), 6u);
  for (const PidGains& g : organ_gains) {
    EXPECT_DOUBLE_EQ(g.kp, 500.0);
    EXPECT_DOUBLE_EQ(g.ki, 0.1);
    EXPECT_DOUBLE_EQ(g.kd, 50.0);
  }
  EXPECT_EQ(source.rfind("tune job '", 0), 0u) << source;
  EXPECT_EQ(actuator, tune->actuator);
}

TEST(TuningHelpers, UnitsFollowTheActuatorKind) {
  const Project dlr = loadProject(projectFile("dlr_8dof"));
  EXPECT_EQ(gainUnits(dlr.model), (std::vector<std::string>{"N/m", "N/(m s)", "N s/m"}));
  const Project organ = loadProject(projectFile("organ_breathing"));
  EXPECT_EQ(gainUnits(organ.model), (std::vector<std::string>{"N m/rad", "N m/(rad s)", "N m s/rad"}));
}

TEST(TuningHelpers, SetNamesAreUnique) {
  std::vector<GainSetEntry> sets;
  EXPECT_EQ(uniqueSetName(sets, ""), "set 1");
  sets.push_back({"set 1", {}, std::nullopt});
  EXPECT_EQ(uniqueSetName(sets, ""), "set 2");
  EXPECT_EQ(uniqueSetName(sets, "soft"), "soft");
  sets.push_back({"soft", {}, std::nullopt});
  EXPECT_EQ(uniqueSetName(sets, "soft"), "soft 2");
  sets.push_back({"soft 2", {}, std::nullopt});
  EXPECT_EQ(uniqueSetName(sets, "soft"), "soft 3");
}

TEST(TuningHelpers, RelayOptionsLeaveTheDefaultsToTheEngine) {
  const Project dlr = loadProject(projectFile("dlr_8dof"));
  const RelayOptions automatic = relayOptionsFor(dlr.model, 2);
  EXPECT_EQ(automatic.actuator, 2);
  EXPECT_EQ(automatic.hysteresis, 0.0);
  EXPECT_EQ(automatic.relay_amplitude, 0.0);
  const RelayOptions given = relayOptionsFor(dlr.model, 0, 5000.0, 0.002, 6.0);
  EXPECT_DOUBLE_EQ(given.hysteresis, 0.002);
  EXPECT_DOUBLE_EQ(given.relay_amplitude, 5000.0);
  EXPECT_DOUBLE_EQ(given.duration_s, 6.0);
}

// The panel in a real ImGui context without a renderer, on the DLR project.
class TuningPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    state_ = std::make_unique<workbench::AppState>(state_dir_.path());
    ASSERT_TRUE(state_->openProject(projectFile("dlr_8dof")));
  }
  void TearDown() override { state_.reset(); }

  void frame() {
    frames_.frame("PID tuning", [&] { drawTuningPanel(*state_, panel_); });
    state_->applyQueued();
  }

  // Hover, press and release on a named widget of the last frame.
  void click(const std::string& name) {
    frames_.click("PID tuning", name, [&] { drawTuningPanel(*state_, panel_); });
    state_->applyQueued();
  }

  void finishJobs() {
    state_->jobs.waitAll();
    state_->jobs.poll(*state_);
  }

  ImGuiFrames frames_{{700, 900}};
  // The state folder, one per test and process (it was named by gtest's
  // random seed, the start time in milliseconds, which two parallel ctest
  // processes can share); removed with everything in it after the test.
  test::TempDir state_dir_;
  std::unique_ptr<workbench::AppState> state_;
  TuningPanelState panel_;
};

TEST_F(TuningPanelTest, ShowsTheGainsAndRegistersItsWidgets) {
  frame();
  frame();
  ASSERT_EQ(panel_.data->gains.size(), 6u);
  EXPECT_TRUE(sameGains(panel_.data->gains, initialGains(*state_->document.project())));
  EXPECT_DOUBLE_EQ(panel_.data->gains[0].kp, defaultGains(state_->document.project()->model)[0].kp);  // no job sets any
  for (const char* name :
       {"PID tuning/Step response", "PID tuning/Auto-tune", "PID tuning/Keep as set", "PID tuning/kp1",
        "PID tuning/kd6", "PID tuning/actuator3", "PID tuning/set_name", "PID tuning/tab Compare gain sets"})
    EXPECT_TRUE(widgetRegistry().find(name)) << name;
}

TEST_F(TuningPanelTest, StepResponseRunsInTheBackgroundAndKeepsASet) {
  frame();
  frame();
  click("PID tuning/actuator2");
  EXPECT_EQ(panel_.actuator, 1);
  click("PID tuning/Step response");
  EXPECT_FALSE(state_->jobs.running().empty());
  finishJobs();
  frame();
  ASSERT_TRUE(panel_.data->step);
  const TunedStep& step = *panel_.data->step;
  EXPECT_EQ(step.actuator, 1);
  EXPECT_EQ(step.revision, state_->document.compiledRevision());
  const ActuatorLimits& limits = state_->document.project()->model.actuator_limits[1];
  EXPECT_NEAR(step.response.amplitude, 0.02 * (limits.max - limits.min), 1e-12);  // 2 % of the stroke
  EXPECT_EQ(step.response.status, SimulationStatus::Completed);
  // The default gains place the loop at 15 Hz, zeta 0.9: a fast, well damped step.
  EXPECT_GT(step.response.rise_time_s, 0.0);
  EXPECT_LT(step.response.rise_time_s, 0.2);
  EXPECT_LT(step.response.overshoot, 0.1);
  EXPECT_TRUE(std::isfinite(step.response.settling_time_s));

  // Keeping the same gains reuses the response (no job); other gains get one computed.
  click("PID tuning/Keep as set");
  EXPECT_TRUE(state_->jobs.running().empty());
  ASSERT_EQ(panel_.data->sets.size(), 1u);
  EXPECT_EQ(panel_.data->sets[0].name, "set 1");
  ASSERT_TRUE(panel_.data->sets[0].step);
  panel_.data->gains[1].kp *= 0.25;
  click("PID tuning/Keep as set");
  ASSERT_EQ(panel_.data->sets.size(), 2u);
  EXPECT_FALSE(panel_.data->sets[1].step);
  finishJobs();
  frame();
  ASSERT_TRUE(panel_.data->sets[1].step);
  EXPECT_EQ(panel_.data->sets[1].step->actuator, 1);
  // A quarter of the stiffness: slower.
  EXPECT_GT(panel_.data->sets[1].step->response.rise_time_s, panel_.data->sets[0].step->response.rise_time_s);
  EXPECT_EQ(state_->log.count(workbench::LogLevel::Error), 0);
}

TEST_F(TuningPanelTest, BandwidthOfTheDefaultGains) {
  frame();
  frame();
  click("PID tuning/Bandwidth");
  finishJobs();
  frame();
  ASSERT_TRUE(panel_.data->frequency);
  const FrequencyResponse& f = panel_.data->frequency->result;
  EXPECT_EQ(f.status, SimulationStatus::Completed);
  EXPECT_EQ(f.points.size(), 12u);
  // The 15 Hz, zeta 0.9 placement on the legs' effective inertia at home: a closed-loop
  // bandwidth of a few hertz to about 15 Hz.
  EXPECT_GT(f.bandwidth_hz, 2.0);
  EXPECT_LT(f.bandwidth_hz, 15.0);
  EXPECT_NEAR(f.points.front().gain_db, 0.0, 0.5);  // tracks at 0.2 Hz
}

TEST_F(TuningPanelTest, AnotherProjectStartsFromItsOwnGains) {
  frame();
  panel_.data->gains[0].kp = 1.0;
  const auto before = panel_.data;
  ASSERT_TRUE(state_->openProject(projectFile("organ_breathing")));
  frame();
  EXPECT_NE(panel_.data, before);  // jobs of the old project finish into the old object
  ASSERT_EQ(panel_.data->gains.size(), 6u);
  EXPECT_DOUBLE_EQ(panel_.data->gains[0].kp, 500.0);
  EXPECT_NE(panel_.data->gains_source.find("tune job"), std::string::npos);
}

// One tuning path (issue 15): the panel's Auto-tune and the project's tune
// job run the same relay policy (autoTune) from the same starting gains, so
// they suggest the same Ziegler-Nichols gains for the same input, digit for
// digit (on the organ platform, where the tune job names crank 1).
TEST_F(TuningPanelTest, AutoTuneSuggestsTheTuneJobsGains) {
  ASSERT_TRUE(state_->openProject(projectFile("organ_breathing")));
  frame();
  frame();
  const Project& project = *state_->document.project();
  const JobSpec* tune = nullptr;
  for (const JobSpec& job : project.jobs)
    if (std::holds_alternative<TuneJobSpec>(job.spec)) tune = &job;
  ASSERT_NE(tune, nullptr);
  TuneJobSpec relay_only = std::get<TuneJobSpec>(tune->spec);
  relay_only.relay = true;
  relay_only.optimise = false;
  JobSpec job = *tune;
  job.spec = relay_only;
  test::TempDir out;
  const JobOutcome outcome = runJob(project, job, out.path());
  ASSERT_EQ(outcome.metrics.value("relay_converged", false), true) << outcome.message;

  EXPECT_EQ(panel_.actuator, relay_only.actuator);
  click("PID tuning/Auto-tune");
  finishJobs();
  frame();
  ASSERT_TRUE(panel_.data->relay);
  ASSERT_TRUE(panel_.data->relay->result.converged) << panel_.data->relay->result.message;
  const PidGains& suggested = panel_.data->gains[panel_.actuator];
  EXPECT_EQ(suggested.kp, outcome.metrics["ziegler_nichols_kp"].get<double>());
  EXPECT_EQ(suggested.ki, outcome.metrics["ziegler_nichols_ki"].get<double>());
  EXPECT_EQ(suggested.kd, outcome.metrics["ziegler_nichols_kd"].get<double>());
}

// Issue 14, case 13: the state folder belongs to this test in this process
// (its name holds the pid and the test's name), not to whichever test started
// in the same millisecond.
TEST_F(TuningPanelTest, Issue14Case13_EachTestHasAStateFolderOfItsOwn) {
  const std::string folder = state_dir_.path().filename().string();
  EXPECT_NE(folder.find(std::to_string(::getpid())), std::string::npos) << folder;
  EXPECT_NE(folder.find("TuningPanelTest_Issue14Case13_EachTestHasAStateFolderOfItsOwn"), std::string::npos) << folder;
  EXPECT_TRUE(std::filesystem::is_directory(state_dir_.path()));
}

}  // namespace
}  // namespace stewart::panels
