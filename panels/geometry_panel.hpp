#pragma once
// Geometry panel: every model parameter of the project's "platform" section
// with its unit, edited live (the viewport and the margins follow as you
// type, one undo step per field); the limit margins at the pose shown
// (stroke or crank range, joint cone angles, serial-axis range), the
// Jacobian's condition there, and the reachable workspace at the home
// orientation (computed in the background).

#include <string>

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct GeometryPanelState {
  int workspace_samples = 21;  // per axis
};

void drawGeometryPanel(workbench::AppState& state, GeometryPanelState& panel);

// The unit of a platform parameter from its key ("base_radius" -> "m",
// "max_velocity_deg" -> "deg/s"); rotary = the family's actuators are
// cranks or arms. Empty when the value has no unit.
std::string parameterUnit(const std::string& key, const std::string& parent, bool rotary);

}  // namespace stewart::panels
