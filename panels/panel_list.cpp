#include "panels/panel_states.hpp"

namespace stewart::panels {

const std::vector<PanelEntry>& panelList() {
  static const std::vector<PanelEntry> panels = {
      {"Project", [](workbench::AppState& s, PanelStates& p) { drawProjectPanel(s, p.project); }},
      {"Geometry", [](workbench::AppState& s, PanelStates& p) { drawGeometryPanel(s, p.geometry); }},
      // helper trajsim: entries (Trajectory, Simulation)
      {"Trajectory", [](workbench::AppState& s, PanelStates& p) { drawTrajectoryPanel(s, p.trajectory); }},
      {"Simulation", [](workbench::AppState& s, PanelStates& p) { drawSimulationPanel(s, p.simulation); }},
      // helper optim: entries (PID tuning, Optimisation)
      {"PID tuning", [](workbench::AppState& s, PanelStates& p) { drawTuningPanel(s, p.tuning); }},
      {"Optimisation", [](workbench::AppState& s, PanelStates& p) { drawOptimisationPanel(s, p.optimisation); }},
      {"Render",
       [](workbench::AppState& s, PanelStates& p) {
         drawRenderPanel(s, p.render, p.viewport_camera ? &*p.viewport_camera : nullptr);
       }},
      {"Compare", [](workbench::AppState& s, PanelStates& p) { drawComparePanel(s, p.compare); }},
      {"Log", [](workbench::AppState& s, PanelStates& p) { drawLogPanel(s, p.log); }},
  };
  return panels;
}

}  // namespace stewart::panels
