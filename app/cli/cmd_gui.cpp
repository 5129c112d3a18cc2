// `stewart gui [PROJECT]`: the GUI workbench in a window, or offscreen with
// --headless (scripted input, screenshots) for tests and CI.

#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "app/cli/cli_common.hpp"
#include "app/gui/gui_runner.hpp"
#include "engine/core/error.hpp"

namespace stewart::cli {
namespace {

struct GuiCliOptions {
  std::string project;
  bool headless = false;
  std::string script;
  std::string screenshot;
  std::string size = "1600x900";
  long frames = 0;
  bool fps = false;
  std::string state_dir;
  bool no_recovery = false;
  int msaa = 4;
};

int runGuiCommand(const GuiCliOptions& options) {
  gui::GuiRunOptions run;
  run.app.project = options.project;
  run.app.state_dir = options.state_dir;
  run.app.offer_recovery = !options.no_recovery;
  run.app.viewport_msaa = options.msaa;
  if (!options.project.empty() && !std::filesystem::exists(options.project))
    throw InputError(options.project + ": no such project file");
  run.headless = options.headless;
  run.script = options.script;
  run.screenshot = options.screenshot;
  std::tie(run.width, run.height) = parseFrameSize(options.size, "--size", options.msaa);
  run.max_frames = options.frames;
  run.fps_report = options.fps;
  return gui::runGui(run);
}

}  // namespace

Command addGuiCommand(CLI::App& root) {
  auto options = std::make_shared<GuiCliOptions>();
  CLI::App* app =
      root.add_subcommand("gui", "The GUI workbench (a window; --headless renders offscreen through OSMesa)");
  app->add_option("project", options->project, "Project file to open");
  app->add_flag("--headless", options->headless,
                "Run offscreen (no display needed): replay --script, write --screenshot");
  app->add_option("--script", options->script,
                  "Scripted input to replay (clicks at named widgets, keys, typed values, waits, checks); "
                  "see docs/GUI.md");
  app->add_option("--screenshot", options->screenshot, "PNG of the whole window written when the run ends");
  app->add_option("--size", options->size, "Window size in pixels, WIDTHxHEIGHT")->capture_default_str();
  app->add_option("--frames", options->frames,
                  "Stop after this many frames (window: 0 = until closed; headless without a script: default 3)")
      ->check(wholeIn(0, 1'000'000'000));
  app->add_flag("--fps", options->fps, "Print frame-time statistics when the run ends");
  app->add_option("--state-dir", options->state_dir,
                  "Folder of the recent-files list and autosaves (default $STEWART_GUI_STATE_DIR, "
                  "$XDG_STATE_HOME/stewart or ~/.local/state/stewart)");
  app->add_option("--msaa", options->msaa, "Multisampling of the 3D viewport (0 = none; llvmpipe draws faster)")
      ->check(wholeIn(0, 16))
      ->capture_default_str();
  app->add_flag("--no-recovery", options->no_recovery, "Do not offer autosaved changes from an earlier session");
  return {app, [options] { return runGuiCommand(*options); }};
}

}  // namespace stewart::cli
