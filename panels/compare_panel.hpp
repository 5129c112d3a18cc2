#pragma once
// Compare panel (design reviews): a second design, loaded from a project
// file or frozen from the current one as a variant, drawn as a ghost in the
// viewport; the project's jobs run for both in the background and their key
// figures (workspace volume, peak actuator effort, worst-case axis torques,
// tracking errors) and every other metric side by side with differences.

#include <map>
#include <string>

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct ComparePanelState {
  std::string other_path;
  std::map<std::string, bool> selected_jobs;  // by job name; a job not in the map takes its default
  bool key_figures_only = false;
};

void drawComparePanel(workbench::AppState& state, ComparePanelState& panel);

}  // namespace stewart::panels
