// The GUI workbench run headless (OSMesa) with scripted input: golden
// screenshots of every panel, editing and undo, the unsaved-changes prompt,
// autosave recovery, and script errors. Each test runs the same GuiApp as the
// window, in its own folder under the build's test-output/gui/ (screenshots
// stay there for a person to look at). STEWART_UPDATE_GOLDEN=1 rewrites the
// goldens in tests/golden/gui (then look at them).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/gui/gui_runner.hpp"
#include "app/gui/script.hpp"
#include "app/render/image.hpp"
#include "app/workbench/session_files.hpp"
#include "engine/core/error.hpp"
#include "panels/panel_states.hpp"
#include "tests/app/golden_support.hpp"
#include "tests/test_support.hpp"

namespace stewart::gui {
namespace {

namespace fs = std::filesystem;

// "The picture changed" for the edit checks below (goldens: golden_support.hpp).
constexpr int kChannelTolerance = test::kGoldenChannelTolerance;

fs::path source(const std::string& relative) {
  return fs::path(STEWART_SOURCE_DIR) / relative;
}

// A folder of its own per test (ctest runs tests in parallel processes), with
// a fresh state folder so no recent list or autosave leaks between tests.
class GuiRun : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(STEWART_TEST_OUTPUT_DIR) / "gui" / (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // Runs a script file on a project from `cwd` (relative paths in the
  // script resolve there); returns the exit code.
  int runFile(const fs::path& script, const fs::path& project, const fs::path& cwd, bool offer_recovery = false) {
    GuiRunOptions options;
    options.headless = true;
    options.width = 1280;
    options.height = 800;
    options.script = script;
    options.app.project = project;
    options.app.state_dir = dir_ / "state";
    options.app.offer_recovery = offer_recovery;
    const fs::path previous = fs::current_path();
    fs::current_path(cwd);
    const int code = runGui(options);
    fs::current_path(previous);
    return code;
  }
  // Runs a script (text) in the repository (the Project panel lists projects/
  // from there); screenshots in these scripts use absolute paths.
  int run(const std::string& script_text, const fs::path& project = source("projects/dlr_8dof.json"),
          bool offer_recovery = false) {
    const fs::path script = dir_ / "script.txt";
    std::ofstream(script) << script_text;
    return runFile(script, project, STEWART_SOURCE_DIR, offer_recovery);
  }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

fs::path panelGolden(const std::string& name) {
  return source("tests/golden/gui") / (name + ".png");
}

// The golden's name of a panel: "panel_PID_tuning".
std::string panelGoldenName(std::string panel) {
  for (char& c : panel)
    if (c == ' ') c = '_';
  return "panel_" + panel;
}

// Every panel of the tab bar, with the 8-DOF example open.
class PanelGolden : public GuiRun, public ::testing::WithParamInterface<std::string> {};

TEST_P(PanelGolden, MatchesTheGoldenScreenshot) {
  const std::string panel = GetParam();
  const std::string file = out("panel.png");
  // The project by its path relative to the repository (where run() starts the
  // GUI), so the Log panel's "opened ..." line is the same in every checkout.
  ASSERT_EQ(run("tab \"" + panel + "\"\nframes 3\nscreenshot " + file + "\n", "projects/dlr_8dof.json"), 0);
  const std::string name = panelGoldenName(panel);
  test::expectMatchesGolden(render::readPng(file), panelGolden(name), dir_, name);
}

// Issue 14, case 11: a panel showing one changed limit value (the stroke's
// maximum 2.32 m -> 2.33 m, drawn in the limit table and the parameter field)
// must fail the panel's golden; the old 0.5 % allowance let it pass. The
// project is a copy under the same file name, so only the value differs.
TEST_F(GuiRun, Issue14Case11_APanelShowingAChangedLimitValueFailsTheGolden) {
  nlohmann::json doc = readJsonFile(source("projects/dlr_8dof.json"));
  ASSERT_DOUBLE_EQ(doc["platform"]["actuators"]["max"].get<double>(), 2.32);
  doc["platform"]["actuators"]["max"] = 2.33;
  const fs::path project = dir_ / "dlr_8dof.json";
  std::ofstream(project) << doc.dump(2);
  const std::string file = out("panel.png");
  ASSERT_EQ(run("tab Geometry\nframes 3\nscreenshot " + file + "\n", project), 0);
  test::expectDiffersFromGolden(render::readPng(file), panelGolden("panel_Geometry"), dir_, "panel_Geometry_max_2.33");
}

std::vector<std::string> panelNames() {
  std::vector<std::string> names;
  for (const auto& entry : panels::panelList()) names.emplace_back(entry.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Panels, PanelGolden, ::testing::ValuesIn(panelNames()), [](const auto& info) {
  std::string n = info.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

TEST_F(GuiRun, EditingAGeometryValueChangesTheViewportAndUndoRestoresIt) {
  // The repository's script, run in this test's folder (its screenshots land here).
  ASSERT_EQ(runFile(source("tests/gui/scripts/geometry_edit_undo.txt"), source("projects/dlr_8dof.json"), dir_), 0);
  const render::Image before = render::readPng(out("before_edit.png"));
  const render::Image after = render::readPng(out("after_edit.png"));
  // A 1.2 m -> 1.6 m base moves the base plate and every leg: a large share of the image changes.
  EXPECT_GT(render::compareImages(after, before, kChannelTolerance).fraction_differing, 0.02);
}

TEST_F(GuiRun, RendersAVideoSavesTheViewportAndExportsPlots) {
  ASSERT_EQ(runFile(source("tests/gui/scripts/render_export.txt"), source("projects/dlr_8dof.json"), dir_), 0);
  const fs::path folder = dir_ / "results" / "gui_render";
  ASSERT_TRUE(fs::exists(folder / "heave.mp4"));
  EXPECT_GT(fs::file_size(folder / "heave.mp4"), 1000u);
  const render::Image viewport = render::readPng(folder / "viewport.png");
  EXPECT_GT(viewport.width, 400);
  EXPECT_GT(viewport.height, 300);
  int plots = 0;
  for (const auto& entry : fs::directory_iterator(folder / "plots")) plots += entry.path().extension() == ".png";
  EXPECT_GE(plots, 4);
}

// The panels' scripts (tests/gui/scripts): each runs a capability from its
// panel in the background and checks the result with its own expectations.
struct ScriptCase {
  const char* script;
  const char* project;
};

class PanelScript : public GuiRun, public ::testing::WithParamInterface<ScriptCase> {};

TEST_P(PanelScript, PassesItsExpectations) {
  const ScriptCase c = GetParam();
  EXPECT_EQ(
      runFile(source(std::string("tests/gui/scripts/") + c.script), source(std::string("projects/") + c.project), dir_),
      0);
}

INSTANTIATE_TEST_SUITE_P(Scripts, PanelScript,
                         ::testing::Values(ScriptCase{"trajectory_build.txt", "dlr_8dof.json"},
                                           ScriptCase{"trajectory_pipeline.txt", "dlr_8dof.json"},
                                           ScriptCase{"trajectory_new.txt", "dlr_8dof.json"},
                                           ScriptCase{"simulation_run.txt", "dlr_8dof.json"},
                                           ScriptCase{"simulation_cancel.txt", "organ_breathing.json"},
                                           ScriptCase{"tuning_step.txt", "dlr_8dof.json"},
                                           ScriptCase{"optimisation_run.txt", "dlr_8dof.json"},
                                           ScriptCase{"optimisation_cancel.txt", "dlr_8dof.json"},
                                           ScriptCase{"optimisation_load_case.txt", "dlr_8dof.json"}),
                         [](const auto& info) {
                           std::string n = fs::path(info.param.script).stem().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST_F(GuiRun, OrbitingTheViewportChangesItAndAPresetRestoresIt) {
  const std::string script =
      "screenshot " + out("home.png") + " viewport\ndrag 300 300 420 340\nexpect_viewport_differs " + out("home.png") +
      "\nscroll Viewport/image 2\nclick Viewport/isometric\nexpect_viewport_matches " + out("home.png") + " 0.0005\n";
  EXPECT_EQ(run(script), 0);
}

TEST_F(GuiRun, ComparesTheDesignWithAFrozenVariant) {
  const std::string script = R"(tab Compare
click "Compare/Freeze current as variant"
tab Geometry
set Geometry/platform.geometry.base_radius 1.5
tab Compare
click Compare/Compare
wait_jobs 120
expect_log "key figures"
expect_no_errors
)";
  EXPECT_EQ(run(script), 0);
}

// Issue 14, case 13: wait_jobs is a progress watchdog, not a deadline. The
// organ project's 120 s breathing simulation takes about ten seconds of wall
// time (more on a busy machine) and reports progress every 1 % of its steps:
// `wait_jobs 3` waits for all of it, where a 3 s deadline failed.
TEST_F(GuiRun, Issue14Case13_WaitJobsWaitsForAJobThatKeepsProgressing) {
  const std::string script = R"(tab Simulation
frames 2
click Simulation/Run
wait_jobs 3
expect_log "simulation breathing_model: completed at t = 120.000 s"
expect_no_errors
)";
  EXPECT_EQ(run(script, source("projects/organ_breathing.json")), 0);
}

// Issue 14, case 13: a scripted run draws the same whatever the machine's
// speed. The status bar's frame rate and the log's times follow script time
// (frames x 1/60 s); in wall time a busy machine changed the "0 fps" of the
// panel goldens. The second run spends extra real time (as a slow machine
// would) and must still match the first exactly.
TEST_F(GuiRun, Issue14Case13_AScriptedRunDrawsTheSameWhateverTheMachinesSpeed) {
  ASSERT_EQ(run("tab Log\nframes 40\nscreenshot " + out("fast.png") + "\n", "projects/dlr_8dof.json"), 0);
  ASSERT_EQ(run("tab Log\nwait 0.7\nframes 40\nscreenshot " + out("slow.png") + "\n", "projects/dlr_8dof.json"), 0);
  const render::ImageDiff diff =
      render::compareImages(render::readPng(out("slow.png")), render::readPng(out("fast.png")), 0);
  EXPECT_EQ(diff.fraction_differing, 0.0) << "largest channel difference " << diff.max_channel_difference;
}

// wait_progress with nothing running names the script line and fails (exit 1)
// instead of waiting: the script's assumption that a job runs was wrong.
TEST_F(GuiRun, WaitProgressWithoutARunningJobFails) {
  EXPECT_EQ(run("frames 1\nwait_progress 0.1\n"), 1);
}

TEST_F(GuiRun, AFailedExpectationNamesTheScriptLineAndExitsWithOne) {
  EXPECT_EQ(run("frames 1\nexpect_value /platform/geometry/base_radius 99\n"), 1);
}

TEST_F(GuiRun, AnUnknownWidgetIsBadInput) {
  EXPECT_EQ(run("click Geometry/no_such_widget\n"), 2);
}

TEST_F(GuiRun, TheUnsavedChangesPromptCancelsOrDiscards) {
  const std::string script = R"(tab Geometry
set Geometry/platform.geometry.base_radius 1.5
expect_dirty true
key ctrl+n
click "Unsaved changes/Cancel"
expect_dirty true
expect_value /platform/geometry/base_radius 1.5
key ctrl+n
click "Unsaved changes/Discard"
expect_dirty false
expect_value /name "untitled hexapod"
expect_log "discarded unsaved changes"
)";
  EXPECT_EQ(run(script), 0);
}

TEST_F(GuiRun, OpensAProjectFromTheFolderBrowser) {
  const std::string script = R"(tab Project
click "Project/Browse..."
click "Project/browse projects/"
double_click "Project/browse organ_breathing.json"
expect_value /platform/family rss6
expect_dirty false
expect_log "opened"
)";
  EXPECT_EQ(run(script), 0);
}

TEST_F(GuiRun, TunedGainsGoIntoTheSimulateJobsAsOneUndoableEdit) {
  const std::string script = R"script(tab "PID tuning"
click "PID tuning/Write to simulate jobs"
expect_value /jobs/6/control/gains/0/kp 9037549 1
expect_value /jobs/13/control/gains/0/kp 9037549 1
expect_log "wrote the tuned gains to 2 simulate job(s)"
expect_dirty true
key ctrl+z
expect_dirty false
expect_no_errors
)script";
  EXPECT_EQ(run(script), 0);
}

TEST_F(GuiRun, SaveAsWritesTheEditedProjectAtomically) {
  const fs::path copy = dir_ / "copy.json";
  const std::string script =
      "tab Geometry\nset Geometry/platform.geometry.platform_radius 0.8\ntab Project\n"
      "click \"Project/save as path\"\ntype " +
      copy.string() + "\nclick \"Project/Save As\"\nframes 2\nexpect_dirty false\nexpect_no_errors\n";
  ASSERT_EQ(run(script), 0);
  const nlohmann::json saved = readJsonFile(copy);
  EXPECT_DOUBLE_EQ(saved["platform"]["geometry"]["platform_radius"].get<double>(), 0.8);
  EXPECT_TRUE(stewart::test::temporaryFilesIn(copy.parent_path()).empty());
  // The original is untouched.
  EXPECT_DOUBLE_EQ(
      readJsonFile(source("projects/dlr_8dof.json"))["platform"]["geometry"]["platform_radius"].get<double>(), 1.2);
}

TEST_F(GuiRun, AnAutosaveLeftByACrashIsOfferedAndRecovered) {
  // What a crashed session leaves behind: the autosave of the project with an edit.
  nlohmann::json edited = readJsonFile(source("projects/dlr_8dof.json"));
  edited["platform"]["geometry"]["base_radius"] = 1.35;
  workbench::AutosaveStore store(dir_ / "state" / "autosave");
  ASSERT_FALSE(store.write(source("projects/dlr_8dof.json"), edited).has_value());
  const std::string script = "frames 2\nscreenshot " + out("offer.png") +
                             "\nclick \"Recover/Recover\"\nexpect_value /platform/geometry/base_radius 1.35\n"
                             "expect_dirty true\nexpect_log \"recovered unsaved changes\"\n";
  EXPECT_EQ(run(script, source("projects/dlr_8dof.json"), true), 0);
}

TEST_F(GuiRun, DecliningRecoveryRemovesTheAutosave) {
  nlohmann::json edited = readJsonFile(source("projects/dlr_8dof.json"));
  edited["name"] = "edited";
  workbench::AutosaveStore store(dir_ / "state" / "autosave");
  ASSERT_FALSE(store.write(source("projects/dlr_8dof.json"), edited).has_value());
  EXPECT_EQ(run("click \"Recover/Discard\"\nexpect_dirty false\n", source("projects/dlr_8dof.json"), true), 0);
  EXPECT_FALSE(store.find(source("projects/dlr_8dof.json")).has_value());
}

TEST(Script, ParsesCommandsQuotesAndComments) {
  const Script s = parseScript("# a comment\n\nclick \"Unsaved changes/Save\"  # trailing\nframes 3\n", "s.txt");
  ASSERT_EQ(s.commands.size(), 2u);
  EXPECT_EQ(s.commands[0].line, 3);
  EXPECT_EQ(s.commands[0].name, "click");
  ASSERT_EQ(s.commands[0].args.size(), 1u);
  EXPECT_EQ(s.commands[0].args[0], "Unsaved changes/Save");
  EXPECT_EQ(s.commands[1].args[0], "3");
}

TEST(Script, RejectsUnknownCommandsAndWrongArgumentCounts) {
  try {
    parseScript("frames 1\nclik Geometry/x\n", "s.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.txt:2: unknown command \"clik\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseScript("frames\n", "s.txt"), InputError);
  EXPECT_THROW(parseScript("set a\n", "s.txt"), InputError);
  EXPECT_THROW(parseScript("type \"unterminated\n", "s.txt"), InputError);
}

}  // namespace
}  // namespace stewart::gui
