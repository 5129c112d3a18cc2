#include "panels/simulation_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "app/workbench/app_state.hpp"
#include "panels/trajectory_panel.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

namespace {

constexpr double kDeg = 57.29577951308232;

const TrajectorySpec* findSpec(const Project* project, const std::string& name) {
  if (!project) return nullptr;
  for (const auto& spec : project->trajectories)
    if (spec.name == name) return &spec;
  return nullptr;
}

// Selects the simulation's motion (adding it back if the timeline lost it), then applies `change` to the timeline.
void onSimulationMotion(workbench::AppState& state, const std::string& label,
                        std::function<void(workbench::AppState&, const workbench::Motion&)> change) {
  state.queue(label, [change](workbench::AppState& s) {
    if (!s.simulation) return;
    const std::string name = "simulation " + s.simulation->trajectory;
    auto it = std::find_if(s.motions.begin(), s.motions.end(), [&](const auto& m) { return m.name == name; });
    if (it == s.motions.end()) {
      s.showMotion(workbench::simulationMotion(*s.simulation));
    } else if (s.selected_motion != static_cast<int>(it - s.motions.begin())) {
      s.selected_motion = static_cast<int>(it - s.motions.begin());
      s.timeline.time = it->startTime();
    }
    if (const workbench::Motion* m = s.selectedMotion(); m && !m->empty()) change(s, *m);
  });
}

void drawGains(const Project& project, const std::string& trajectory) {
  const SimulationOptions options = simulationOptionsFor(project, trajectory, 1e-3, true);
  const Model& model = project.model;
  std::vector<PidGains> gains = options.control.gains.empty() ? defaultGains(model) : options.control.gains;
  const bool rotary = model.isRotary();
  const char* kp_unit = rotary ? "N m/rad" : "N/m";
  const char* ki_unit = rotary ? "N m/(rad s)" : "N/(m s)";
  const char* kd_unit = rotary ? "N m s/rad" : "N s/m";
  const std::string job = simulationSettingsFor(project, trajectory).job;
  ImGui::Text("Gains: %s", job.empty() ? "defaults for this model (no simulate job for this trajectory)"
                                       : ("from the project's job \"" + job + "\"").c_str());
  if (ImGui::BeginTable("gains", 5,
                        ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("leg");
    ImGui::TableSetupColumn((std::string("kp [") + kp_unit + "]").c_str());
    ImGui::TableSetupColumn((std::string("ki [") + ki_unit + "]").c_str());
    ImGui::TableSetupColumn((std::string("kd [") + kd_unit + "]").c_str());
    ImGui::TableSetupColumn("D filter [Hz]");
    ImGui::TableHeadersRow();
    const bool shared = gains.size() == 1;
    for (std::size_t i = 0; i < gains.size(); ++i) {
      const PidGains& g = gains[i];
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      if (shared)
        ImGui::TextUnformatted("all");
      else
        ImGui::Text("%zu", i + 1);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", g.kp);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", g.ki);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", g.kd);
      ImGui::TableNextColumn();
      if (g.derivative_cutoff_hz > 0)
        ImGui::Text("%.4g", g.derivative_cutoff_hz);
      else
        ImGui::TextDisabled("none");
    }
    ImGui::EndTable();
  }
  if (model.family == Family::Rss3Lift)
    ImGui::TextDisabled("The lift's controllers command motor torque: gains are in N m of motor torque per unit.");
}

void drawMetrics(const Model& model, const SimulationResult& r, const TrackingMetrics& m) {
  const bool rotary = model.isRotary();
  const double scale = rotary ? kDeg : 1000.0;
  const char* unit = rotary ? "deg" : "mm";
  const char* effort_unit = rotary ? "N m" : "N";
  ImGui::Text("Tracking over %.3f..%.3f s (commanded minus actual):", m.from_s, m.to_s);
  if (ImGui::BeginTable("metrics", 6,
                        ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    char title[64];
    ImGui::TableSetupColumn("leg");
    std::snprintf(title, sizeof title, "RMS error [%s]", unit);
    ImGui::TableSetupColumn(title);
    std::snprintf(title, sizeof title, "max error [%s]", unit);
    ImGui::TableSetupColumn(title);
    std::snprintf(title, sizeof title, "RMS vel. error [%s/s]", unit);
    ImGui::TableSetupColumn(title);
    std::snprintf(title, sizeof title, "peak effort [%s]", effort_unit);
    ImGui::TableSetupColumn(title);
    ImGui::TableSetupColumn("saturated [%]");
    ImGui::TableHeadersRow();
    for (std::size_t i = 0; i < m.position_error.size(); ++i) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%zu", i + 1);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", m.position_error[i].rms * scale);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", m.position_error[i].max_abs * scale);
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", i < m.velocity_error.size() ? m.velocity_error[i].rms * scale : NAN);
      ImGui::TableNextColumn();
      const double peak = i < m.peak_effort.size() ? m.peak_effort[i] : NAN;
      const double max_force = i < model.actuator_limits.size() ? model.actuator_limits[i].max_force : 0.0;
      if (max_force > 0.0 && peak >= max_force * 0.999)
        ImGui::TextColored(toVec4(kErrorColour), "%.4g (limit %.4g)", peak, max_force);
      else
        ImGui::Text("%.4g", peak);
      ImGui::TableNextColumn();
      const double sat = i < m.saturated_fraction.size() ? m.saturated_fraction[i] * 100.0 : NAN;
      if (sat > 0.0)
        ImGui::TextColored(toVec4(kWarningColour), "%.2f", sat);
      else
        ImGui::Text("%.2f", sat);
    }
    ImGui::EndTable();
  }
  static const char* kAxes[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::string pose = "Pose RMS error:";
  char text[64];
  for (int c = 0; c < 6; ++c) {
    std::snprintf(text, sizeof text, " %s %.3g %s", kAxes[c], m.pose_error[c].rms * (c < 3 ? 1000.0 : kDeg),
                  c < 3 ? "mm" : "deg");
    pose += text;
  }
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextUnformatted(pose.c_str());
  std::string r2 = "R^2 of the pose against the command:";
  for (int c = 0; c < 6; ++c) {
    if (std::isfinite(m.pose_r_squared[c])) {
      std::snprintf(text, sizeof text, " %s %.4f", kAxes[c], m.pose_r_squared[c]);
      r2 += text;
    }
  }
  ImGui::TextUnformatted(r2.c_str());
  ImGui::PopTextWrapPos();
  ImGui::Text("Largest loop drift %.3g mm; %s feedback", r.max_loop_drift_m * 1000.0,
              r.stable_pd ? "stable PD (Tan et al. 2011)" : "explicit PID");
}

void drawPlots(workbench::AppState& state, SimulationPanelState& panel, const Model& model, const SimulationResult& r,
               bool have_errors) {
  const auto rows = static_cast<std::size_t>(r.time.size());
  const int n = static_cast<int>(r.actual_position.cols());
  if (rows < 2 || n == 0 || static_cast<std::size_t>(r.actual_position.rows()) != rows) return;
  const auto column = [rows](const Eigen::MatrixXd& m, int i) {
    return std::span<const double>(m.col(i).data(), rows);
  };
  if (panel.plotted != r.time.data()) {
    panel.plotted = r.time.data();
    for (PlotView* view : {&panel.position_view, &panel.error_view, &panel.effort_view}) view->auto_fit = true;
  }
  PlotConfig config;
  config.cursor_x = state.timeline.time;
  const ImVec2 size{ImGui::GetContentRegionAvail().x, 200.0f};
  const auto scrub = [&](const PlotResult& result) {
    if (!result.clicked) return;
    const double t = result.clicked_x;
    onSimulationMotion(state, "scrub", [t](workbench::AppState& s, const workbench::Motion&) { s.timeline.time = t; });
  };
  std::vector<PlotSeries> series;
  for (int i = 0; i < n; ++i) {
    const uint32_t colour = plotPaletteColour(i);
    series.push_back({"leg " + std::to_string(i + 1), r.time, column(r.actual_position, i), colour, false});
    series.push_back(
        {"leg " + std::to_string(i + 1) + " commanded", r.time, column(r.commanded_position, i), colour, true});
  }
  const ActuatorRangeLimits limits = commonActuatorLimits(model);
  config.y_label = model.isRotary() ? "actuator angle" : "leg length";
  config.y_unit = model.actuatorUnit();
  config.legend = false;  // twelve entries would hide the lines; the hover box names them
  if (limits.max > limits.min) {
    config.y_limit_low = limits.min;
    config.y_limit_high = limits.max;
  }
  ImGui::TextDisabled("Actuator positions: actual solid, commanded dashed (same colour per leg).");
  fitToDataAndLimits(panel.position_view, series, config.y_limit_low, config.y_limit_high);
  scrub(plot("sim positions", config, series, panel.position_view, size));
  trackItem("plot positions");
  config.y_limit_low.reset();
  config.y_limit_high.reset();
  config.legend = true;
  if (have_errors) {
    const Eigen::MatrixXd& e = panel.feedback->error_display;
    series.clear();
    for (int i = 0; i < n && i < e.cols(); ++i)
      series.push_back({"leg " + std::to_string(i + 1), r.time, column(e, i), plotPaletteColour(i), false});
    config.y_label = "tracking error";
    config.y_unit = model.isRotary() ? "deg" : "mm";
    scrub(plot("sim errors", config, series, panel.error_view, size));
    trackItem("plot errors");
  }
  if (static_cast<std::size_t>(r.effort.rows()) == rows) {
    series.clear();
    for (int i = 0; i < n && i < r.effort.cols(); ++i)
      series.push_back({"leg " + std::to_string(i + 1), r.time, column(r.effort, i), plotPaletteColour(i), false});
    double max_force = 0.0;
    for (const auto& l : model.actuator_limits)
      if (l.max_force > 0.0) max_force = max_force > 0.0 ? std::min(max_force, l.max_force) : l.max_force;
    if (max_force > 0.0) {
      config.y_limit_low = -max_force;
      config.y_limit_high = max_force;
    }
    config.y_label = "effort";
    config.y_unit = model.isRotary() ? "N m" : "N";
    fitToDataAndLimits(panel.effort_view, series, config.y_limit_low, config.y_limit_high);
    scrub(plot("sim efforts", config, series, panel.effort_view, size));
    trackItem("plot efforts");
  }
}

// Loads the simulate job's step and feed-forward into the fields when the trajectory changes.
void loadOptions(SimulationPanelState& panel, const Project& project, const std::string& name) {
  if (panel.options_for == name) return;
  panel.options_for = name;
  if (const SimulationOptions* options = simulationSettingsFor(project, name).options) {
    panel.step_s = options->physics.step_s;
    panel.feedforward = options->control.feedforward;
  } else {
    const SimulationOptions defaults;
    panel.step_s = defaults.physics.step_s;
    panel.feedforward = defaults.control.feedforward;
  }
}

}  // namespace

std::string simulationJobName(const std::string& trajectory) {
  return "simulation " + trajectory;
}

const SimulateJobSpec* simulateJobFor(const Project& project, const std::string& trajectory, std::string* job_name) {
  for (const JobSpec& job : project.jobs)
    if (const auto* s = std::get_if<SimulateJobSpec>(&job.spec); s && s->trajectory == trajectory) {
      if (job_name) *job_name = job.name;
      return s;
    }
  if (job_name) job_name->clear();
  return nullptr;
}

SimulationSettingsSource simulationSettingsFor(const Project& project, const std::string& trajectory) {
  SimulationSettingsSource out;
  if (const SimulateJobSpec* job = simulateJobFor(project, trajectory, &out.job)) {
    out.options = &job->options;
    out.payload = job->payload;
    out.metrics_from = job->metrics_from;
    return out;
  }
  const TrajectorySpec* spec = findSpec(&project, trajectory);
  const auto* lift = spec ? std::get_if<LiftProfileSourceSpec>(&spec->source) : nullptr;
  for (const JobSpec& job : project.jobs) {
    const auto* study = std::get_if<LiftStudyJobSpec>(&job.spec);
    if (!study || !lift) continue;
    const auto& list = study->trajectories;
    // An empty list means all of paper 002's lift tests (not other lift profiles).
    if (list.empty() ? lift->paper002_test == 0 : std::find(list.begin(), list.end(), trajectory) == list.end())
      continue;
    out.job = job.name;
    out.options = &study->options;
    if (lift->loaded) out.payload = study->test_payload;
    return out;
  }
  return out;
}

SimulationOptions simulationOptionsFor(const Project& project, const std::string& trajectory, double step_s,
                                       bool feedforward, bool ideal_plant) {
  SimulationOptions options;
  if (const SimulationOptions* from = simulationSettingsFor(project, trajectory).options) options = *from;
  options.physics.step_s = step_s;
  options.control.feedforward = feedforward;
  if (ideal_plant) options = onIdealPlant(options);
  // The panel plots and plays the result: samples finer than 1 ms add memory, not information.
  options.record_every = std::max(1, static_cast<int>(std::floor(1e-3 / step_s + 1e-9)));
  return options;
}

PoseTrajectory cropTrajectory(const PoseTrajectory& trajectory, double duration_s) {
  if (!(duration_s > 0.0) || trajectory.times.empty() || duration_s >= trajectory.duration()) return trajectory;
  PoseTrajectory out;
  out.origin = trajectory.origin;
  const double end = trajectory.times.front() + duration_s;
  for (std::size_t k = 0; k < trajectory.times.size(); ++k) {
    if (trajectory.times[k] > end + 1e-12 && out.times.size() >= 2) break;
    out.times.push_back(trajectory.times[k]);
    out.poses.push_back(trajectory.poses[k]);
  }
  return out;
}

workbench::JobFinish simulationJob(std::shared_ptr<const Project> project, const TrajectorySpec& spec,
                                   SimulationOptions options, double duration_s, long revision,
                                   std::shared_ptr<SimulationFeedback> feedback, workbench::JobControl& control) {
  const std::string name = spec.name;
  if (auto missing = missingOptionalSource(spec)) {
    // Like the project's jobs: an optional recording that is absent skips the run, it is not an error.
    const std::string why = *missing;
    return [name, why, feedback](workbench::AppState& s) {
      s.log.warning(simulationJobName(name) + ": skipped, " + why);
      feedback->failed_name = name;
      feedback->error = "Skipped: " + why;
    };
  }
  try {
    Model model = project->model;
    const SimulationSettingsSource settings = simulationSettingsFor(*project, name);
    if (settings.payload) model.payload = *settings.payload;
    const double metrics_from = settings.metrics_from;
    const std::string job_name = settings.job;
    control.setStatus("building the trajectory");
    const BuiltTrajectory built = buildTrajectory(model, spec);
    const PoseTrajectory commanded = cropTrajectory(built.trajectory, duration_s);
    const double t0 = commanded.times.empty() ? 0.0 : commanded.times.front();
    const double total = commanded.duration();
    const auto start = std::chrono::steady_clock::now();
    double reported = -1.0;
    control.setProgress(0.02);
    const auto progress = [&](double f) {
      control.setProgress(0.02 + 0.98 * f);
      if (f - reported < 0.005 && f < 1.0) return;  // the status string is locked and copied: not every step
      reported = f;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char text[96];
      std::snprintf(text, sizeof text, "t = %.2f of %.2f s, %.2fx real time", f * total, total,
                    wall > 0.0 ? f * total / wall : 0.0);
      control.setStatus(text);
    };
    SimulationResult result = simulateTrajectory(model, commanded, options, progress, control.cancelFlag());
    TrackingMetrics metrics = trackingMetrics(model, result, t0 + metrics_from);
    const double scale = model.isRotary() ? kDeg : 1000.0;
    Eigen::MatrixXd errors = (result.commanded_position - result.actual_position) * scale;
    return [name, revision, result = std::move(result), metrics = std::move(metrics), errors = std::move(errors),
            feedback, job_name](workbench::AppState& s) mutable {
      s.simulation = workbench::SimulationRun{name, revision, std::move(result)};
      const SimulationResult& r = s.simulation->result;
      feedback->result_key = r.time.data();
      feedback->metrics = std::move(metrics);
      feedback->error_display = std::move(errors);
      feedback->gains_source = job_name.empty() ? "default gains" : "job " + job_name;
      if (feedback->failed_name == name) feedback->failed_name.clear(), feedback->error.clear();
      if (r.samples() > 0) s.showMotion(workbench::simulationMotion(*s.simulation));
      char text[160];
      std::snprintf(text, sizeof text, ": %s at t = %.3f s, %.2fx real time (%.2f s wall)",
                    simulationStatusName(r.status), r.stop_time_s, r.real_time_factor, r.wall_time_s);
      std::string line = simulationJobName(name) + text + (r.message.empty() ? "" : "; " + r.message);
      if (r.status == SimulationStatus::Diverged)
        s.log.warning(line);
      else
        s.log.info(line);
    };
  } catch (const std::exception& e) {
    const std::string message = e.what();
    return [name, message, feedback](workbench::AppState& s) {
      s.log.error(simulationJobName(name) + ": " + message);
      feedback->failed_name = name;
      feedback->error = message;
    };
  }
}

void drawSimulationPanel(workbench::AppState& state, SimulationPanelState& panel) {
  auto project = state.document.project();
  if (!project || project->trajectories.empty()) {
    ImGui::TextDisabled("The project has no trajectories to simulate.");
    return;
  }
  std::vector<std::string> names;
  for (const auto& t : project->trajectories) names.push_back(t.name);
  panel.selected = std::clamp(panel.selected, 0, static_cast<int>(names.size()) - 1);
  ImGui::SetNextItemWidth(260);
  combo("trajectory", &panel.selected, names);
  const std::string& name = names[panel.selected];
  const TrajectorySpec* spec = findSpec(project.get(), name);
  loadOptions(panel, *project, name);

  // Options.
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 7.0f);
  inputDouble("step [s]", &panel.step_s, "%.3g");
  panel.step_s = std::clamp(panel.step_s, 1e-5, 0.05);
  helpMarker("Control and physics step. The paper 001 runs use 1 ms; smaller steps are slower but stiffer.");
  ImGui::SameLine(0, 20);
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 7.0f);
  inputDouble("duration [s]", &panel.duration_s, "%.3g");
  panel.duration_s = std::max(0.0, panel.duration_s);
  helpMarker("Simulate only the first seconds of the trajectory; 0 = all of it.");
  ImGui::SameLine(0, 20);
  checkbox("feed-forward", &panel.feedforward);
  helpMarker("Add the inverse-dynamics effort of the commanded motion to each PID's output.");
  if (const SimulationOptions* job = simulationSettingsFor(*project, name).options; job && !job->plant.ideal()) {
    ImGui::SameLine(0, 20);
    checkbox("ideal plant", &panel.ideal_plant);
    helpMarker(("The job simulates a plant that differs from the controller's model: " +
                plantSummary(project->model, job->plant) +
                ". Tick to simulate the model itself (the ideal plant) instead.")
                   .c_str());
  }
  const bool gains_open = ImGui::CollapsingHeader("Controller gains");
  trackItem("Controller gains");
  if (gains_open) drawGains(*project, name);

  // Run / cancel / progress.
  const std::string job_name = simulationJobName(name);
  std::optional<workbench::JobInfo> job;
  for (const auto& info : state.jobs.running())
    if (info.name.rfind("simulation ", 0) == 0) job = info;  // one simulation at a time: they share the cores
  ImGui::BeginDisabled(job.has_value() || !spec);
  if (button("Run") && spec) {
    const SimulationOptions options =
        simulationOptionsFor(*project, name, panel.step_s, panel.feedforward, panel.ideal_plant);
    const long revision = state.document.compiledRevision();
    const double duration = panel.duration_s;
    auto feedback = panel.feedback;
    const TrajectorySpec copy = *spec;
    state.jobs.start(job_name, [project, copy, options, duration, revision, feedback](workbench::JobControl& c) {
      return simulationJob(project, copy, options, duration, revision, feedback, c);
    });
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!job.has_value() || job->cancel_requested);
  if (button("Cancel") && job) {
    const int id = job->id;
    state.queue("cancel simulation", [id](workbench::AppState& s) { s.jobs.cancel(id); });
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (job) {
    ImGui::ProgressBar(static_cast<float>(job->progress), {-1, 0},
                       (job->name + ": " + (job->status.empty() ? "starting" : job->status)).c_str());
  } else {
    ImGui::TextDisabled("Runs in the background; the result plays in the viewport.");
  }
  if (panel.feedback->failed_name == name && !panel.feedback->error.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(toVec4(kErrorColour), "%s", panel.feedback->error.c_str());
    ImGui::PopTextWrapPos();
  }

  if (!state.simulation) {
    ImGui::TextDisabled("No simulation yet.");
    return;
  }
  const workbench::SimulationRun& run = *state.simulation;
  const SimulationResult& r = run.result;

  // Playback of the result (the simulation itself is a batch job).
  const char* playback_help =
      "The simulation runs as a batch job; Pause, Step and Reset act on the playback of its result on the timeline.";
  const workbench::Motion* shown = state.selectedMotion();
  const bool playing_this = shown && shown->name == "simulation " + run.trajectory && state.timeline.playing;
  if (button(playing_this ? "Pause" : "Play"))
    onSimulationMotion(state, "play/pause", [playing_this](workbench::AppState& s, const workbench::Motion&) {
      s.timeline.playing = !playing_this;
    });
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", playback_help);
  ImGui::SameLine();
  if (button("Step"))
    onSimulationMotion(state, "step", [](workbench::AppState& s, const workbench::Motion& m) {
      const int i = std::min(m.sampleAt(s.timeline.time) + 1, static_cast<int>(m.times.size()) - 1);
      s.timeline.playing = false;
      s.timeline.time = m.times[i];
    });
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", playback_help);
  ImGui::SameLine();
  if (button("Reset"))
    onSimulationMotion(state, "reset", [](workbench::AppState& s, const workbench::Motion& m) {
      s.timeline.playing = false;
      s.timeline.time = m.startTime();
    });
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", playback_help);
  ImGui::SameLine();
  ImGui::TextDisabled("playback of \"%s\"", run.trajectory.c_str());

  // Status.
  const ImVec4 colour = r.status == SimulationStatus::Completed  ? toVec4(kOkColour)
                        : r.status == SimulationStatus::Diverged ? toVec4(kErrorColour)
                                                                 : toVec4(kWarningColour);
  ImGui::TextColored(colour, "%s", simulationStatusName(r.status));
  ImGui::SameLine();
  ImGui::Text("at t = %.3f s: %ld steps, %.2f s wall, %.2fx real time", r.stop_time_s, r.steps, r.wall_time_s,
              r.real_time_factor);
  if (!r.message.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextUnformatted(r.message.c_str());
    ImGui::PopTextWrapPos();
  }
  if (run.revision != state.document.compiledRevision())
    ImGui::TextColored(toVec4(kWarningColour), "Computed for an earlier version of the project: run again.");
  if (panel.feedback->result_key != r.time.data() && r.samples() >= 2 &&
      r.commanded_position.rows() == r.actual_position.rows()) {
    // A result this panel did not start (or one from before a reopen of the panel): derive its figures here.
    panel.feedback->metrics = trackingMetrics(project->model, r);
    panel.feedback->error_display =
        (r.commanded_position - r.actual_position) * (project->model.isRotary() ? kDeg : 1000.0);
    panel.feedback->gains_source.clear();
    panel.feedback->result_key = r.time.data();
  }
  const bool have_figures = panel.feedback->result_key == r.time.data() && !r.time.empty();
  if (have_figures && !panel.feedback->gains_source.empty())
    ImGui::TextDisabled("Trajectory \"%s\", %s.", run.trajectory.c_str(), panel.feedback->gains_source.c_str());
  if (have_figures && ImGui::CollapsingHeader("Tracking metrics", ImGuiTreeNodeFlags_DefaultOpen))
    drawMetrics(project->model, r, panel.feedback->metrics);
  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextDisabled("Click a plot to move the timeline there; wheel zooms, drag pans, double-click fits.");
    drawPlots(state, panel, project->model, r, have_figures);
  }
}

}  // namespace stewart::panels
