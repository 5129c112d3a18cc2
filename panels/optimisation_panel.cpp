#include "panels/optimisation_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <variant>

#include "app/workbench/app_state.hpp"
#include "engine/project/project.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

std::string optimisationUnsupportedReason(const Model& model) {
  if (model.family != Family::Hexapod)
    return std::string("Only hexapods with serial axes are supported; this project's platform family is ") +
           familyName(model.family) + ".";
  if (model.serial_axes.empty())
    return "Only hexapods with serial axes are supported; this hexapod has no serial axis.";
  return {};
}

std::vector<std::string> optimisationObjectives(const Project& project) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < project.model.serial_axes.size(); ++k) out.push_back("axis" + std::to_string(7 + k));
  for (const LoadCase& load : project.load_cases) out.push_back("load:" + load.name);
  return out;
}

void applyOptimiseDefaults(const Project& project, const std::string& objective, OptimisationPanelState& panel) {
  const OptimizeJobSpec* chosen = nullptr;
  const JobSpec* chosen_job = nullptr;
  for (const JobSpec& job : project.jobs)
    if (const auto* o = std::get_if<OptimizeJobSpec>(&job.spec); o && o->objective == objective) {
      chosen = o;
      chosen_job = &job;
      break;
    }
  const WorstCaseOptions defaults;
  panel.base = chosen ? chosen->options : defaults;
  panel.defaults_from = chosen_job ? chosen_job->name : std::string();
  const WorstCaseOptions& o = panel.base;
  panel.control_points = o.control_points;
  panel.t_end = o.t_end;
  panel.starts = o.starts;
  panel.seed = static_cast<int>(std::min<std::uint64_t>(o.seed, std::numeric_limits<int>::max()));
  panel.maximise_plus = std::find(o.signs.begin(), o.signs.end(), 1) != o.signs.end();
  panel.maximise_minus = std::find(o.signs.begin(), o.signs.end(), -1) != o.signs.end();
  panel.limit_leg_forces = o.limit_leg_forces;
}

WorstCaseOptions optimisationOptions(const OptimisationPanelState& panel) {
  WorstCaseOptions o = panel.base;
  o.control_points = panel.control_points;
  o.t_end = panel.t_end;
  o.starts = panel.starts;
  o.seed = static_cast<std::uint64_t>(std::max(0, panel.seed));
  o.signs.clear();
  if (panel.maximise_plus) o.signs.push_back(1);
  if (panel.maximise_minus) o.signs.push_back(-1);
  o.limit_leg_forces = panel.limit_leg_forces;
  std::vector<double> peaks;
  for (double t : o.peak_times)
    if (t > 0.0 && t < o.t_end && static_cast<int>(peaks.size()) < o.starts) peaks.push_back(t);
  o.peak_times = std::move(peaks);
  return o;
}

double staticRatio(const WorstCaseResult& result, int sign_index) {
  if (sign_index < 0 || sign_index >= static_cast<int>(result.signs.size())) return NAN;
  const WorstCaseSign& sign = result.signs[sign_index];
  const double reference = result.static_estimate.value;
  if (!result.static_estimate.applies || sign.best_run < 0 || reference == 0.0) return NAN;
  return std::abs(result.runs[sign.best_run].peak_value) / std::abs(reference);
}

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr ImGuiTableFlags kTableFlags =
    ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp;

std::string jobName(const std::string& objective) {
  return "optimisation " + objective;
}

const char* signLabel(int sign) {
  return sign > 0 ? "+" : "-";
}

std::string motionName(const workbench::OptimisationRun& run, int sign_index) {
  return "worst case " + run.objective + (run.result.signs[sign_index].sign > 0 ? " +" : " -");
}

// A number field tracked as `name` (its frame only, so a scripted click lands in it) with `text` after it.
bool intField(const char* name, const char* text, int* value, float width) {
  ImGui::SetNextItemWidth(width);
  const bool changed = ImGui::InputScalar((std::string("##") + name).c_str(), ImGuiDataType_S32, value);
  trackItem(name);
  ImGui::SameLine(0, 4);
  ImGui::TextUnformatted(text);
  return changed;
}
bool doubleField(const char* name, const char* text, double* value, float width) {
  ImGui::SetNextItemWidth(width);
  const bool changed = ImGui::InputDouble((std::string("##") + name).c_str(), value, 0.0, 0.0, "%.4g");
  trackItem(name);
  ImGui::SameLine(0, 4);
  ImGui::TextUnformatted(text);
  return changed;
}

void drawSettings(workbench::AppState& state, OptimisationPanelState& panel,
                  const std::shared_ptr<const Project>& project, const std::vector<std::string>& objectives) {
  ImGui::SetNextItemWidth(240);
  if (combo("objective", &panel.objective, objectives))
    applyOptimiseDefaults(*project, objectives[panel.objective], panel);
  helpMarker(
      "axis7, axis8: the serial axis's joint torque (reflected drive inertia included); load:NAME: one "
      "component of the wrench through a cut (the project's load_cases).");
  if (panel.defaults_from.empty())
    ImGui::TextDisabled("Settings: the solver's defaults (no optimize job for this objective).");
  else
    ImGui::TextDisabled("Settings from the project's job '%s'.", panel.defaults_from.c_str());

  intField("N", "control points N", &panel.control_points, 70);
  panel.control_points = std::clamp(panel.control_points, 7, 200);
  helpMarker("Cubic B-spline control points per motor (paper 000: 30); at least 7.");
  ImGui::SameLine(0, 20);
  doubleField("t_end", "t_end [s]", &panel.t_end, 70);
  panel.t_end = std::clamp(panel.t_end, 0.1, 60.0);

  intField("starts", "starts", &panel.starts, 70);
  panel.starts = std::clamp(panel.starts, 1, 50);
  helpMarker(
      "Starts per sign: random motions and peak instants from the seed (the first start peaks at the knot "
      "nearest t_end/2).");
  ImGui::SameLine(0, 20);
  intField("seed", "seed", &panel.seed, 90);
  panel.seed = std::max(0, panel.seed);
  ImGui::SameLine(0, 20);
  checkbox("maximise +", &panel.maximise_plus);
  ImGui::SameLine();
  checkbox("maximise -", &panel.maximise_minus);
  if (!panel.maximise_plus && !panel.maximise_minus) panel.maximise_plus = true;
  checkbox("limit leg forces", &panel.limit_leg_forces);
  helpMarker(
      "Bound each leg's force (the inverse dynamics with the legs' masses) by its max_force, derated in the "
      "direction of motion to zero at max_velocity, as the simulation's actuator model does: the worst case is "
      "then one the actuators can deliver. Off: paper 000's problem (stroke, velocity, acceleration only).");

  const std::string objective = objectives[panel.objective];
  const std::string name = jobName(objective);
  const bool running = state.jobs.isRunning(name);
  ImGui::BeginDisabled(running);
  if (button("Optimise")) {
    panel.error.clear();
    try {
      const WorstCaseObjective resolved =
          parseWorstCaseObjective(project->model, project->load_cases, objective, "objective");
      const WorstCaseOptions options = optimisationOptions(panel);
      const long revision = state.document.compiledRevision();
      panel.running_solves = (options.starts + options.screening_starts) * static_cast<int>(options.signs.size());
      panel.started = std::chrono::steady_clock::now();
      state.log.info("optimisation " + objective + ": N " + std::to_string(options.control_points) + ", t_end " +
                     std::to_string(options.t_end) + " s, " + std::to_string(options.starts) + " start(s) per sign");
      state.jobs.start(
          name,
          [project, resolved, options, revision, objective](workbench::JobControl& control) -> workbench::JobFinish {
            control.setStatus("solving");
            WorstCaseResult result = solveWorstCase(
                project->model, resolved, options, [&control](double f) { control.setProgress(f); },
                control.cancelFlag());
            return [project, revision, objective, result = std::move(result)](workbench::AppState& s) mutable {
              workbench::OptimisationRun run{objective, revision, std::move(result)};
              if (run.result.ok)
                s.log.info("optimisation " + objective + ": " + run.result.message);
              else
                s.log.warning("optimisation " + objective + ": " + run.result.message);
              s.optimisation = std::move(run);
              // Motions of the signs with a feasible best run; the last one added stays selected.
              for (int k = 0; k < static_cast<int>(s.optimisation->result.signs.size()); ++k)
                if (!s.optimisation->result.signs[k].motion.time.empty())
                  s.showMotion(workbench::optimisationMotion(project->model, *s.optimisation, k));
            };
          });
    } catch (const std::exception& e) {
      panel.error = e.what();
      state.log.error("optimisation " + objective + ": " + panel.error);
    }
  }
  ImGui::EndDisabled();
  if (running) {
    for (const workbench::JobInfo& job : state.jobs.running())
      if (job.name == name) {
        ImGui::SameLine();
        // The solves (starts of each sign, screening included) run several at once, one per
        // core: the bar is their combined progress.
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - panel.started).count();
        const std::string overlay = std::to_string(static_cast<int>(100.0 * job.progress)) + " % of " +
                                    std::to_string(panel.running_solves) + " solves, " +
                                    std::to_string(static_cast<int>(elapsed)) + " s";
        ImGui::ProgressBar(static_cast<float>(job.progress), {200, 0}, overlay.c_str());
        ImGui::SameLine();
        ImGui::BeginDisabled(job.cancel_requested);
        if (button("Cancel")) state.jobs.cancel(job.id);
        ImGui::EndDisabled();
      }
  }
  if (!panel.error.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(toVec4(kErrorColour), "%s", panel.error.c_str());
    ImGui::PopTextWrapPos();
  }
}

void drawSignTable(workbench::AppState& state, OptimisationPanelState& panel,
                   const std::shared_ptr<const Project>& project, const workbench::OptimisationRun& run) {
  const WorstCaseResult& r = run.result;
  const StaticEstimate& st = r.static_estimate;
  const std::string unit = r.unit;
  if (st.applies)
    ImGui::Text("Static estimate alpha I + M_L = %.4g rad/s^2 x %.4g kg m^2 + %.4g N m = %.4g N m", st.alpha,
                st.inertia, st.load, st.value);
  else
    ImGui::Text("Value at rest in the neutral configuration: %.4g %s (no static estimate for a load case)", st.value,
                unit.c_str());
  if (!ImGui::BeginTable("signs", 7, kTableFlags)) return;
  ImGui::TableSetupColumn("sign");
  ImGui::TableSetupColumn(("peak [" + unit + "]").c_str());
  ImGui::TableSetupColumn("at [s]");
  ImGui::TableSetupColumn(st.applies ? ("static [" + unit + "]").c_str() : ("at rest [" + unit + "]").c_str());
  ImGui::TableSetupColumn("ratio");
  ImGui::TableSetupColumn("runs ok");
  ImGui::TableSetupColumn("");
  ImGui::TableHeadersRow();
  for (int k = 0; k < static_cast<int>(r.signs.size()); ++k) {
    const WorstCaseSign& sign = r.signs[k];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::Text("%s", signLabel(sign.sign));
    ImGui::TableNextColumn();
    if (sign.best_run < 0) {
      ImGui::TextColored(toVec4(kErrorColour), "no feasible run");
      for (int c = 0; c < 4; ++c) ImGui::TableNextColumn();
      ImGui::Text("0 / %d", r.options.starts);
      ImGui::TableNextColumn();
      continue;
    }
    const WorstCaseRun& best = r.runs[sign.best_run];
    ImGui::TextColored(toVec4(best.ok() ? kOkColour : kWarningColour), "%.4g", best.peak_value);
    ImGui::TableNextColumn();
    ImGui::Text("%.3f", best.peak_time_s);
    ImGui::TableNextColumn();
    ImGui::Text("%.4g", sign.sign * st.value);
    ImGui::TableNextColumn();
    const double ratio = staticRatio(r, k);
    if (std::isfinite(ratio))
      ImGui::Text("%.3f", ratio);
    else
      ImGui::TextDisabled("-");
    ImGui::TableNextColumn();
    ImGui::Text("%d / %d", sign.converged_runs, r.options.starts);
    if (ImGui::IsItemHovered() && sign.converged_runs > 0)
      ImGui::SetTooltip("peaks of the converged runs: best %.4g, median %.4g, worst %.4g %s", sign.best, sign.median,
                        sign.worst, unit.c_str());
    ImGui::TableNextColumn();
    ImGui::PushID(k);
    if (button((std::string("Play ") + signLabel(sign.sign)).c_str())) {
      const std::string name = motionName(run, k);
      panel.result_sign = k;  // the plots and active limits follow the motion played
      state.queue("play " + name, [project, k](workbench::AppState& s) {
        if (!s.optimisation || k >= static_cast<int>(s.optimisation->result.signs.size())) return;
        s.showMotion(workbench::optimisationMotion(project->model, *s.optimisation, k));
        s.timeline.playing = true;
      });
    }
    ImGui::PopID();
  }
  ImGui::EndTable();
}

void drawRunsTable(const WorstCaseResult& r) {
  if (!ImGui::BeginTable("runs", 8, kTableFlags)) return;
  ImGui::TableSetupColumn("sign");
  ImGui::TableSetupColumn("start");
  ImGui::TableSetupColumn("t* [s]");
  ImGui::TableSetupColumn("status");
  ImGui::TableSetupColumn("iter.");
  ImGui::TableSetupColumn(("peak [" + r.unit + "]").c_str());
  ImGui::TableSetupColumn("at [s]");
  ImGui::TableSetupColumn("time [s]");
  ImGui::TableHeadersRow();
  for (const WorstCaseRun& run : r.runs) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::Text("%s", signLabel(run.sign));
    ImGui::TableNextColumn();
    ImGui::Text("%d", run.start + 1);
    ImGui::TableNextColumn();
    ImGui::Text("%.3f", run.peak_instant_s);
    ImGui::TableNextColumn();
    const ImU32 colour = run.ok() ? kOkColour : (run.feasible ? kWarningColour : kErrorColour);
    ImGui::TextColored(toVec4(colour), "%s%s%s", run.solve.status.c_str(), run.feasible ? "" : " (infeasible)",
                       run.best_iterate ? " (best iterate)" : "");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%d refinements, %d peak moves, %d cone samples%s%s", run.refinements, run.peak_moves,
                        run.constraint_samples,
                        run.limits.worst.empty() ? "" : "\nworst violation: ", run.limits.worst.c_str());
    ImGui::TableNextColumn();
    ImGui::Text("%d", run.solve.iterations);
    ImGui::TableNextColumn();
    if (run.feasible)
      ImGui::Text("%.4g", run.peak_value);
    else
      ImGui::TextDisabled("-");
    ImGui::TableNextColumn();
    ImGui::Text("%.3f", run.peak_time_s);
    ImGui::TableNextColumn();
    ImGui::Text("%.2f", run.solve.wall_time_s);
  }
  ImGui::EndTable();
}

void drawActiveLimits(const WorstCaseRun& run) {
  if (run.limits.active.empty()) {
    ImGui::TextDisabled("No limit is active (within 0.1 %%) in this motion.");
    return;
  }
  if (!ImGui::BeginTable("active limits", 5, kTableFlags)) return;
  ImGui::TableSetupColumn("motor");
  ImGui::TableSetupColumn("limit");
  ImGui::TableSetupColumn("from..to [s]");
  ImGui::TableSetupColumn("of time [%]");
  ImGui::TableSetupColumn("at peak");
  ImGui::TableHeadersRow();
  for (const ActiveLimit& a : run.limits.active) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(a.motor.c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(a.limit.c_str());
    ImGui::TableNextColumn();
    ImGui::Text("%.3f..%.3f", a.first_s, a.last_s);
    ImGui::TableNextColumn();
    ImGui::Text("%.1f", 100.0 * a.fraction);
    ImGui::TableNextColumn();
    if (a.at_peak)
      ImGui::TextColored(toVec4(kWarningColour), "yes");
    else
      ImGui::TextDisabled("no");
  }
  ImGui::EndTable();
}

void drawPlots(const workbench::AppState& state, OptimisationPanelState& panel, const Model& model,
               const workbench::OptimisationRun& run) {
  const WorstCaseResult& r = run.result;
  const workbench::Motion* shown = state.selectedMotion();
  // The timeline's time as a cursor when it plays one of this run's motions.
  std::optional<double> cursor;
  for (int k = 0; k < static_cast<int>(r.signs.size()); ++k)
    if (shown && shown->name == motionName(run, k)) cursor = state.timeline.time;

  std::vector<PlotSeries> values;
  for (int k = 0; k < static_cast<int>(r.signs.size()); ++k) {
    const MotionSamples& m = r.signs[k].motion;
    if (m.time.empty()) continue;
    values.push_back(
        {std::string("maximise ") + signLabel(r.signs[k].sign), m.time, m.value, plotPaletteColour(k), false});
  }
  if (!values.empty()) {
    PlotConfig config;
    config.y_label = r.objective;
    config.y_unit = r.unit;
    config.cursor_x = cursor;
    if (r.static_estimate.applies) {
      // The static estimate as the reference both signs are compared with.
      config.y_limit_low = -std::abs(r.static_estimate.value);
      config.y_limit_high = std::abs(r.static_estimate.value);
    }
    plot("value plot", config, values, panel.value_view, {0, 190});
    if (r.static_estimate.applies) ImGui::TextDisabled("red dashed: +- static estimate alpha I + M_L");
  }

  std::vector<std::string> sign_names;
  for (const WorstCaseSign& s : r.signs) sign_names.push_back(std::string("maximise ") + signLabel(s.sign));
  panel.result_sign = std::clamp(panel.result_sign, 0, static_cast<int>(r.signs.size()) - 1);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Motion of");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(120);
  combo("##motion sign", &panel.result_sign, sign_names);
  ImGui::SameLine();
  ImGui::TextUnformatted("showing");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(170);
  combo("##motors", &panel.motion_plot, {"legs [m]", "serial axes [deg]"});
  const MotionSamples& m = r.signs[panel.result_sign].motion;
  if (m.time.empty()) {
    ImGui::TextDisabled("No feasible motion for this sign.");
    return;
  }
  const int legs = model.legCount();
  const int first = panel.motion_plot == 0 ? 0 : legs;
  const int last = panel.motion_plot == 0 ? legs : static_cast<int>(m.position.cols());
  const double scale = panel.motion_plot == 0 ? 1.0 : kRadToDeg;
  std::vector<std::vector<double>> columns;
  columns.reserve(std::max(0, last - first));
  std::vector<PlotSeries> series;
  for (int c = first; c < last; ++c) {
    std::vector<double> column(m.position.rows());
    for (Eigen::Index i = 0; i < m.position.rows(); ++i) column[i] = m.position(i, c) * scale;
    columns.push_back(std::move(column));
    const std::string label =
        c < legs ? "leg " + std::to_string(c + 1)
                 : (c - legs < static_cast<int>(model.serial_axes.size()) ? model.serial_axes[c - legs].name
                                                                          : "axis " + std::to_string(7 + c - legs));
    series.push_back({label, m.time, columns.back(), 0, false});
  }
  if (series.empty()) {
    ImGui::TextDisabled("No motor of this kind.");
    return;
  }
  PlotConfig config;
  config.y_label = panel.motion_plot == 0 ? "leg length" : "axis angle";
  config.y_unit = panel.motion_plot == 0 ? "m" : "deg";
  config.cursor_x = cursor;
  plot("motion plot", config, series, panel.motion_view, {0, 190});
}

}  // namespace

void drawOptimisationPanel(workbench::AppState& state, OptimisationPanelState& panel) {
  auto project = state.document.project();
  if (!project) {
    ImGui::TextDisabled("No valid project: fix the document to optimise it.");
    return;
  }
  const Model& model = project->model;
  if (const std::string reason = optimisationUnsupportedReason(model); !reason.empty()) {
    ImGui::TextColored(toVec4(kWarningColour), "%s", reason.c_str());
    ImGui::TextDisabled("The worst case optimises the motion of the six legs and the serial axes 7 and 8 (paper 000).");
    return;
  }
  const std::vector<std::string> objectives = optimisationObjectives(*project);
  const std::string key = state.document.path().string() + "|" + std::to_string(objectives.size());
  if (panel.source_key != key) {
    panel.source_key = key;
    panel.objective = 0;
    panel.error.clear();
    applyOptimiseDefaults(*project, objectives.front(), panel);
  }
  panel.objective = std::clamp(panel.objective, 0, static_cast<int>(objectives.size()) - 1);

  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled(
      "The motion of every motor, within every limit, that maximises the objective at its worst "
      "instant (paper 000), for each sign, against the static estimate.");
  ImGui::PopTextWrapPos();
  drawSettings(state, panel, project, objectives);

  if (!state.optimisation) {
    ImGui::TextDisabled("No optimisation run yet.");
    return;
  }
  const workbench::OptimisationRun& run = *state.optimisation;
  ImGui::Separator();
  ImGui::Text("Result: %s (N %d, t_end %.3g s, %d start(s), %.1f s)", run.objective.c_str(),
              run.result.options.control_points, run.result.options.t_end, run.result.options.starts,
              run.result.wall_time_s);
  if (run.revision != state.document.compiledRevision())
    ImGui::TextColored(toVec4(kWarningColour), "Computed for an earlier version of the project.");
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextColored(toVec4(run.result.ok ? kOkColour : kWarningColour), "%s", run.result.message.c_str());
  ImGui::PopTextWrapPos();
  if (run.result.signs.empty()) return;
  drawSignTable(state, panel, project, run);
  drawPlots(state, panel, model, run);
  if (ImGui::CollapsingHeader("Runs")) drawRunsTable(run.result);
  const WorstCaseSign& sign = run.result.signs[panel.result_sign];
  if (sign.best_run >= 0 &&
      ImGui::CollapsingHeader(("Active limits (maximise " + std::string(signLabel(sign.sign)) + ")").c_str(),
                              ImGuiTreeNodeFlags_DefaultOpen))
    drawActiveLimits(run.result.runs[sign.best_run]);
}

}  // namespace stewart::panels
