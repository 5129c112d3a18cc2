#pragma once
// `stewart gui`: runs the GUI workbench in a GLFW window, or offscreen
// through OSMesa (--headless), optionally replaying a script (script.hpp)
// and writing a screenshot at the end. Both backends run the same GuiApp.

#include <filesystem>
#include <optional>
#include <string>

#include "app/gui/gui_app.hpp"

namespace stewart::gui {

struct GuiRunOptions {
  GuiOptions app;
  bool headless = false;
  int width = 1600, height = 900;    // pixels
  std::filesystem::path script;      // empty = none
  std::filesystem::path screenshot;  // written when the run ends; empty = none
  // Stop after this many frames (0 = until the window is closed; headless
  // without a script runs 3 frames).
  long max_frames = 0;
  bool fps_report = false;  // print frame-time statistics at the end
};

// Returns the process exit code: 0 success, 1 a script expectation failed,
// 2 bad input (unreadable script, unknown widget, no display).
int runGui(const GuiRunOptions& options);

}  // namespace stewart::gui
