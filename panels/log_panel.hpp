#pragma once
// Log panel: every message, warning and error since the application started.

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct LogPanelState {
  bool show_info = true, show_warnings = true, show_errors = true;
  bool follow = true;  // keep the newest line in view
};

void drawLogPanel(workbench::AppState& state, LogPanelState& panel);

}  // namespace stewart::panels
