#pragma once
// The state every panel keeps between frames (the GUI application owns it),
// and the list of panels the tab bar shows, in order.

#include <optional>
#include <string>
#include <vector>

#include "engine/scene/scene_builder.hpp"
#include "panels/compare_panel.hpp"
#include "panels/geometry_panel.hpp"
#include "panels/log_panel.hpp"
#include "panels/project_panel.hpp"
#include "panels/render_panel.hpp"
#include "panels/timeline_panel.hpp"
// helper trajsim: includes
#include "panels/simulation_panel.hpp"
#include "panels/trajectory_panel.hpp"
// helper optim: includes
#include "panels/optimisation_panel.hpp"
#include "panels/tuning_panel.hpp"

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct PanelStates {
  std::string selected_tab;  // set to bring a tab to the front on the next frame
  SceneOptions scene_options;
  bool show_ghost = true;
  ProjectPanelState project;
  GeometryPanelState geometry;
  TimelinePanelState timeline;
  LogPanelState log;
  RenderPanelState render;
  ComparePanelState compare;
  std::optional<Camera> viewport_camera;  // set by the GUI each frame (the render panel can use it)
  // helper trajsim: states
  TrajectoryPanelState trajectory;
  SimulationPanelState simulation;
  // helper optim: states
  TuningPanelState tuning;
  OptimisationPanelState optimisation;
};

struct PanelEntry {
  const char* name;  // tab label and widget scope: "Geometry"
  void (*draw)(workbench::AppState& state, PanelStates& panels);
};
// Every panel, in tab order.
const std::vector<PanelEntry>& panelList();

}  // namespace stewart::panels
