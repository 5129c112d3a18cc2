#pragma once
// Project panel: new, open, save, save as, recent files, the project's name
// and description, and the validation message naming the field it concerns.

#include <string>

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct ProjectPanelState {
  std::string open_path;     // typed path of a project file to open
  std::string save_as_path;  // typed path to save to
  bool focus_open = false;   // Ctrl+O: put the keyboard in the open field
  bool focus_save_as = false;
  bool browsing = false;      // the folder browser is shown
  std::string browse_folder;  // the folder it lists
};

void drawProjectPanel(workbench::AppState& state, ProjectPanelState& panel);

}  // namespace stewart::panels
