// The Project panel shows a failed save and lets the user replace a read-only
// file on purpose (issue 14, case 6: read-only projects were overwritten
// without a word).

#include "panels/project_panel.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/workbench/app_state.hpp"
#include "tests/panels/imgui_frames.hpp"
#include "tests/test_support.hpp"

namespace stewart::panels {
namespace {

namespace fs = std::filesystem;

TEST(ProjectPanel, AReadOnlyFileIsNamedAndReplacedOnlyByItsButton) {
  const fs::path dir = test::freshTestDir("panels", "project_read_only");
  const fs::path file = dir / "p.json";
  fs::copy_file(test::exampleProject("dlr_8dof.json"), file);
  fs::permissions(file, fs::perms::owner_read | fs::perms::group_read);
  workbench::AppState state(dir / "state");
  ASSERT_TRUE(state.openProject(file));
  state.document.setValue("/platform/geometry/base_radius", 1.3);
  ProjectPanelState panel;
  ImGuiFrames frames;
  const auto draw = [&] { drawProjectPanel(state, panel); };

  // find() reads the last complete frame: draw, then start the next one.
  const auto drawn = [&] {
    frames.frame("Project", draw);
    widgetRegistry().beginFrame();
  };
  drawn();
  EXPECT_FALSE(widgetRegistry().find("Project/Replace the read-only file")) << "no failure yet";
  frames.click("Project", "Project/Save", draw);
  state.applyQueued();
  ASSERT_TRUE(state.save_failure.has_value());
  EXPECT_TRUE(state.save_failure->read_only);
  EXPECT_TRUE(state.document.dirty());

  drawn();
  ASSERT_TRUE(widgetRegistry().find("Project/Replace the read-only file"));
  frames.click("Project", "Project/Replace the read-only file", draw);
  state.applyQueued();
  EXPECT_FALSE(state.save_failure.has_value());
  EXPECT_FALSE(state.document.dirty());
  EXPECT_DOUBLE_EQ(readJsonFile(file)["platform"]["geometry"]["base_radius"].get<double>(), 1.3);
}

}  // namespace
}  // namespace stewart::panels
