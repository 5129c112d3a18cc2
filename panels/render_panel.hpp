#pragma once
// Render/export panel: a trajectory as an MP4 video or PNG frames (the same
// renderer and code as `stewart render`), the viewport as a PNG, and the
// plots of the last built trajectory and simulation as PNG charts. Renders
// run in the background with progress and cancel.

#include <string>

#include "engine/scene/scene.hpp"

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct RenderPanelState {
  int trajectory = 0;  // index into the project's trajectories
  std::string output = "results/video.mp4";
  int width = 1280, height = 720, fps = 30;
  int camera = 0;     // 0 = the viewport's camera, then presets, then the project's cameras
  int colouring = 3;  // none, position, velocity, worst
  double trail_s = 2.0;
  double from_s = 0.0, to_s = 0.0;  // time window; to 0 = the trajectory's end
  std::string viewport_png = "results/viewport.png";
  std::string plots_folder = "results/plots";
  // Set by the panel, taken by the GUI after the next viewport render (it owns the GL context).
  std::string viewport_png_request;
  bool output_edited = false;  // the user typed a file name: stop following the trajectory's name
};

void drawRenderPanel(workbench::AppState& state, RenderPanelState& panel, const Camera* viewport_camera);

}  // namespace stewart::panels
