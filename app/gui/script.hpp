#pragma once
// Scripted input for the GUI (stewart gui --script FILE): one command per
// line, '#' starts a comment, arguments separated by spaces, "quoted" when
// they contain spaces. Widgets are named "<panel>/<label>" as the panels
// register them (panels/widgets.hpp); `widgets` lists them.
//
//   frames N                  run N frames with no input (1/60 s each)
//   move NAME | move X Y      put the mouse on a widget's centre or a pixel
//   click NAME | click X Y    press and release the left button there
//   double_click NAME | X Y
//   drag X1 Y1 X2 Y2 [left|right|middle]   press at 1, move in 8 steps to 2, release
//   scroll NAME|X Y STEPS     mouse wheel over a point (positive = up)
//   key CHORD                 press and release, e.g. ctrl+z, ctrl+shift+s, enter, escape, tab
//   type TEXT                 type characters into the focused field
//   set NAME VALUE            click a field, replace its text with VALUE, press enter
//   tab NAME                  bring a panel's tab to the front ("Geometry")
//   wait_jobs [SECONDS]       run frames until no background job runs; fails when no job
//                             progressed for SECONDS (default 120): a watchdog, not a deadline
//   wait_progress FRACTION [SECONDS]   run frames until every running job has reported at least
//                             FRACTION (0..1) of its progress; fails if none runs or one ends first
//   wait SECONDS              run frames for that long in real time (jobs progress meanwhile)
//   screenshot FILE [viewport]   the whole window, or the viewport image only
//   expect_dirty true|false
//   expect_value POINTER VALUE [TOLERANCE]   a document value (JSON pointer)
//   expect_log TEXT           some log line contains TEXT
//   expect_no_errors          the log has no error
//   expect_motion NAME        the timeline has a motion of that name
//   expect_viewport_differs FILE | expect_viewport_matches FILE [TOLERANCE_FRACTION]
//                             compare the viewport with an earlier viewport screenshot
//   widgets                   print every named widget of the last frame (to stdout)
//   measure_fps N             run N frames and print their frame-time statistics
//   quit                      stop the script (as if it ended)
//
// A failed expectation, an unknown widget or a wait whose jobs stall stops
// the run with a message naming the script line.

#include <filesystem>
#include <string>
#include <vector>

namespace stewart::gui {

struct ScriptCommand {
  int line = 0;
  std::string name;
  std::vector<std::string> args;
};

struct Script {
  std::string source;  // file name, for messages
  std::vector<ScriptCommand> commands;
};

// Splits lines into commands and checks every name and argument count.
// Throws stewart::InputError naming the file, line and what was expected.
Script parseScript(const std::string& text, const std::string& source);
Script readScript(const std::filesystem::path& path);

}  // namespace stewart::gui
