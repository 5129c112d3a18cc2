#pragma once
// Optimisation panel: paper 000's worst case (engine/optimization/worst_case.hpp)
// run in the background: the motion of every motor, within every limit, that
// maximises one serial axis's torque or one load case, per sign, against
// the static estimate alpha I + M_L; the runs, the active limits, the value
// over time and the motors' motion, and "Play" to watch a sign's motion.

#include <chrono>
#include <string>
#include <vector>

#include "engine/optimization/worst_case.hpp"
#include "panels/plot_widget.hpp"

namespace stewart {
struct Project;
}

namespace stewart::workbench {
struct AppState;
}

namespace stewart::panels {

struct OptimisationPanelState {
  std::string source_key;  // project the settings were initialised for
  int objective = 0;       // index into optimisationObjectives(project)
  int control_points = 30;
  double t_end = 5.0;
  int starts = 1;
  int seed = 1;
  bool maximise_plus = true, maximise_minus = true;
  bool limit_leg_forces = true;  // WorstCaseOptions::limit_leg_forces
  std::string defaults_from;     // optimize job the settings came from, empty if none
  WorstCaseOptions base;         // that job's other options (moving motors, tolerances, peak instants)
  std::string error;             // last failure to start, shown in the panel
  int result_sign = 0;           // sign shown in the plots and the active limits
  int running_solves = 0;        // starts x signs of the run in progress (its progress moves once per solve)
  std::chrono::steady_clock::time_point started{};
  int motion_plot = 0;  // 0: legs, 1: serial axes
  PlotView value_view, motion_view;
};

void drawOptimisationPanel(workbench::AppState& state, OptimisationPanelState& panel);

// --- helpers without ImGui (tested directly) ---

// Empty when the worst case applies to the project's model, else why not
// ("Only hexapods with serial axes ...").
std::string optimisationUnsupportedReason(const Model& model);
// The objectives the panel offers: "axis7", "axis8" per serial axis, then "load:NAME" per load case.
std::vector<std::string> optimisationObjectives(const Project& project);
// Fills the panel's settings from the project's optimize job for `objective` (the first
// with that objective; none: the first optimize job's N and t_end, else WorstCaseOptions'
// defaults); sets defaults_from.
void applyOptimiseDefaults(const Project& project, const std::string& objective, OptimisationPanelState& panel);
// The solver options: `base` with the panel's N, t_end, starts, seed and signs (the two check
// boxes, +1 first); peak instants outside (0, t_end) or beyond the starts are dropped.
WorstCaseOptions optimisationOptions(const OptimisationPanelState& panel);
// Ratio of a sign's peak to the static estimate (NaN when it does not apply or is 0).
double staticRatio(const WorstCaseResult& result, int sign_index);

}  // namespace stewart::panels
