// Fuzz target of the GUI script reader: text -> gui::parseScript, whose
// commands must have known names and argument counts within their range.
//
//   build-fuzz/tests/fuzz_gui_script_reader -max_total_time=30 CORPUS_DIR

#include <string>

#include "app/gui/script.hpp"
#include "engine/core/error.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace stewart::fuzz {

void guiScriptReader(Input data) {
  gui::Script script;
  try {
    script = gui::parseScript(std::string(asText(data)), "fuzz.txt");
  } catch (const InputError&) {
    return;
  }
  int previous_line = 0;
  for (const gui::ScriptCommand& command : script.commands) {
    if (command.name.empty() || command.line <= previous_line)
      throw FuzzFinding("gui script: a command without a name or out of line order");
    previous_line = command.line;
  }
}

}  // namespace stewart::fuzz
