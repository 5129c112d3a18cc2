#pragma once
// Timeline: choose the motion the viewport plays (a trajectory, a simulation,
// a worst-case motion), play, pause, step and scrub it, at a chosen speed.

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct TimelinePanelState {
  int speed_index = 3;  // into the speed list (1x)
};

void drawTimelinePanel(workbench::AppState& state, TimelinePanelState& panel);

}  // namespace stewart::panels
