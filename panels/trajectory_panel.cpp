#include "panels/trajectory_panel.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "app/workbench/app_state.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

namespace {

constexpr double kDeg = kDegPerRad;

// Draws one JSON value of a trajectory: numbers are document fields, objects and arrays of objects recurse.
void drawValue(workbench::AppState& state, const std::string& pointer, const std::string& key,
               const nlohmann::json& value, const nlohmann::json& trajectory, bool rotary) {
  if (key == "note") return drawNote(value);
  if (value.is_number()) {
    // documentNumber keeps whole numbers (order, seed, test number) whole.
    documentNumber(state, key.c_str(), pointer, trajectoryParameterUnit(key, trajectory, rotary).c_str());
  } else if (value.is_boolean()) {
    bool b = value.get<bool>();
    if (checkbox((key + "##" + pointer).c_str(), &b)) state.queueSetValue(pointer, b);
  } else if (value.is_string()) {
    if (key == "type" || key == "step") {
      ImGui::Text("%s: %s", key.c_str(), value.get<std::string>().c_str());  // changing these changes the schema
    } else {
      // Names, file paths, axes, signals, units: edited in place like the numbers (one undo step per field).
      std::string text = value.get<std::string>();
      ImGui::PushID(pointer.c_str());
      ImGui::SetNextItemWidth(ImGui::GetFontSize() * 16.0f);
      const bool changed = ImGui::InputText(key.c_str(), &text);
      trackItem(dottedPath(pointer));
      const bool deactivated = ImGui::IsItemDeactivated();
      ImGui::PopID();
      if (changed) state.queueSetValue(pointer, text);
      if (deactivated) state.queue("end edit", [](workbench::AppState& s) { s.document.endMerge(); });
    }
  } else if (value.is_array() && !value.empty() && value.front().is_number()) {
    ImGui::TextUnformatted(key.c_str());
    ImGui::Indent();
    const std::string unit = trajectoryParameterUnit(key, trajectory, rotary);
    for (std::size_t i = 0; i < value.size(); ++i) {
      documentArrayNumber(state, ("##" + std::to_string(i)).c_str(), pointer, static_cast<int>(i), unit.c_str());
      if (i + 1 < value.size() && value.size() <= 3) ImGui::SameLine();
    }
    ImGui::Unindent();
  } else if (value.is_array() && !value.empty() && value.front().is_string()) {
    std::string joined;
    for (const auto& item : value) joined += (joined.empty() ? "" : ", ") + item.dump();
    ImGui::Text("%s: %s", key.c_str(), joined.c_str());
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      const auto& item = value[i];
      std::string title = key + " " + std::to_string(i + 1);
      if (item.is_object() && item.contains("step") && item["step"].is_string())
        title = std::to_string(i + 1) + ". " + item["step"].get<std::string>();
      if (ImGui::TreeNodeEx((title + "##" + pointer + std::to_string(i)).c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
        drawValue(state, pointer + "/" + std::to_string(i), key, item, trajectory, rotary);
        ImGui::TreePop();
      }
    }
  } else if (value.is_object()) {
    // What the trajectory is (type, signal, axis, file), then its numbers, then the nested parts
    // (conditioning steps, joint plan), the note last.
    const auto nested = [](const nlohmann::json& v) {
      return v.is_object() || (v.is_array() && !v.empty() && v.front().is_object());
    };
    for (const auto& [child_key, child] : value.items())
      if (child.is_string() && child_key != "note" && child_key != "step")
        drawValue(state, pointer + "/" + child_key, child_key, child, trajectory, rotary);
    for (const auto& [child_key, child] : value.items())
      if (!child.is_string() && !nested(child))
        drawValue(state, pointer + "/" + child_key, child_key, child, trajectory, rotary);
    for (const auto& [child_key, child] : value.items()) {
      if (!nested(child)) continue;
      const std::string child_pointer = pointer + "/" + child_key;
      if (ImGui::TreeNodeEx((child_key + "##" + child_pointer).c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
        drawValue(state, child_pointer, child_key, child, trajectory, rotary);
        ImGui::TreePop();
      }
    }
    if (value.contains("note") && value["note"].is_string())
      drawValue(state, pointer + "/note", "note", value["note"], trajectory, rotary);
  }
}

// Selects the trajectory's motion (adding it if the timeline lost it) and puts the timeline at t.
void showTrajectoryAt(workbench::AppState& state, const std::string& name, double t) {
  state.queue("go to " + std::to_string(t) + " s", [name, t](workbench::AppState& s) {
    const std::string motion = "trajectory " + name;
    auto it = std::find_if(s.motions.begin(), s.motions.end(), [&](const auto& m) { return m.name == motion; });
    if (it != s.motions.end()) {
      s.selected_motion = static_cast<int>(it - s.motions.begin());
    } else if (auto run = s.trajectory_runs.find(name); run != s.trajectory_runs.end()) {
      s.showMotion(workbench::trajectoryMotion(run->second));
    }
    s.timeline.playing = false;
    s.timeline.time = t;
  });
}

ImVec4 marginColour(double margin, double scale) {
  if (!std::isfinite(margin)) return {0.5f, 0.5f, 0.5f, 1.0f};
  if (margin < 0.0) return toVec4(kErrorColour);
  if (scale > 0.0 && margin < 0.1 * scale) return toVec4(kWarningColour);
  return toVec4(kOkColour);
}

void drawSummary(const Model& model, const TrajectoryAnalysis& analysis) {
  using Kind = TrajectoryViolation::Kind;
  const bool rotary = model.isRotary();
  struct Column {
    Kind kind;
    const char* title;
    double scale;  // to the displayed unit
  };
  const Column columns[] = {
      {Kind::Position, rotary ? "range [deg]" : "stroke [mm]", rotary ? kDeg : 1000.0},
      {Kind::Velocity, rotary ? "velocity [deg/s]" : "velocity [m/s]", rotary ? kDeg : 1.0},
      {Kind::Acceleration, rotary ? "accel. [deg/s^2]" : "accel. [m/s^2]", rotary ? kDeg : 1.0},
      {Kind::LowerCone, "lower cone [deg]", kDeg},
      {Kind::UpperCone, "upper cone [deg]", kDeg},
  };
  const LimitSummary& summary = analysis.summary;
  if (summary.actuators.empty()) return;
  ImGui::TextUnformatted("Smallest margin to each limit (negative = exceeded):");
  if (ImGui::BeginTable("summary", 6,
                        ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("leg");
    for (const auto& c : columns) ImGui::TableSetupColumn(c.title);
    ImGui::TableHeadersRow();
    for (int i = 0; i < static_cast<int>(summary.actuators.size()); ++i) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%d", i + 1);
      const auto& limits = model.actuator_limits[std::min<std::size_t>(i, model.actuator_limits.size() - 1)];
      for (const auto& c : columns) {
        ImGui::TableNextColumn();
        const auto& e = summary.at(i, c.kind);
        if (!e.checked) {
          ImGui::TextDisabled("-");
          continue;
        }
        double range = 0.0;  // what "close" is measured against
        if (c.kind == Kind::Position) range = limits.max - limits.min;
        if (c.kind == Kind::Velocity) range = limits.max_velocity;
        if (c.kind == Kind::Acceleration) range = limits.max_acceleration;
        if (c.kind == Kind::LowerCone) range = model.joint_limits.lower_cone_max;
        if (c.kind == Kind::UpperCone) range = model.joint_limits.upper_cone_max;
        ImGui::TextColored(marginColour(e.margin, range), "%.4g", e.margin * c.scale);
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("at t = %.3f s; %d violating samples in %d intervals", e.time, e.violating_samples,
                            e.intervals);
      }
    }
    ImGui::EndTable();
  }
}

void drawViolations(workbench::AppState& state, const std::string& name, const TrajectoryAnalysis& analysis) {
  const auto& violations = analysis.violations;
  if (violations.empty()) {
    ImGui::TextColored(toVec4(kOkColour), "No limit is exceeded.");
    return;
  }
  ImGui::TextColored(toVec4(kErrorColour),
                     "%zu limit violation intervals (click a time to show it):", violations.size());
  const float height = std::min(220.0f, ImGui::GetTextLineHeightWithSpacing() * (violations.size() + 1.5f));
  if (ImGui::BeginTable(
          "violations", 6,
          ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchProp,
          {0, height})) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("time [s]");
    ImGui::TableSetupColumn("leg");
    ImGui::TableSetupColumn("limit");
    ImGui::TableSetupColumn("worst value");
    ImGui::TableSetupColumn("bound");
    ImGui::TableSetupColumn("margin");
    ImGui::TableHeadersRow();
    for (std::size_t k = 0; k < violations.size(); ++k) {
      const TrajectoryViolation& v = violations[k];
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const std::string label = (v.end_time > v.time ? formatRange(v.time, v.end_time) : formatRange(v.time, v.time)) +
                                "##violation" + std::to_string(k);
      if (ImGui::Selectable(label.c_str(), false)) showTrajectoryAt(state, name, v.time);
      trackItem("violation " + std::to_string(k + 1));
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", v.describe().c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%d", v.actuator + 1);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(trajectoryViolationKindName(v.kind));
      ImGui::TableNextColumn();
      ImGui::Text("%.4g %s", v.value, v.unit.c_str());
      ImGui::TableNextColumn();
      if (v.kind == TrajectoryViolation::Kind::Unreachable)
        ImGui::TextDisabled("-");
      else
        ImGui::Text("%.4g %s", v.limit, v.unit.c_str());
      ImGui::TableNextColumn();
      ImGui::TextColored(toVec4(kErrorColour), "%.4g %s", v.margin, v.unit.c_str());
    }
    ImGui::EndTable();
  }
}

// Clicking a plot scrubs the timeline on this trajectory's motion.
void handlePlotClick(workbench::AppState& state, const std::string& name, const PlotResult& r) {
  if (r.clicked) showTrajectoryAt(state, name, r.clicked_x);
}

void drawPlots(workbench::AppState& state, TrajectoryPanelState& panel, const Model& model,
               const workbench::TrajectoryRun& run) {
  const auto& traj = run.built.trajectory;
  if (panel.plotted != traj.times.data()) {
    panel.plotted = traj.times.data();
    for (PlotView* view : {&panel.position_view, &panel.orientation_view, &panel.actuator_view, &panel.velocity_view})
      view->auto_fit = true;
  }
  updatePoseColumns(panel.pose_columns, traj.times, traj.poses);
  PlotConfig config;
  config.cursor_x = state.timeline.time;
  for (const auto& v : run.analysis.violations) config.markers_x.push_back(v.time);
  const float width = ImGui::GetContentRegionAvail().x;
  const ImVec2 size{width, 190.0f};
  static const char* kPoseNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};

  std::vector<PlotSeries> series;
  for (int c = 0; c < 3; ++c) series.push_back({kPoseNames[c], traj.times, panel.pose_columns.values[c]});
  config.y_label = "position";
  config.y_unit = "m";
  handlePlotClick(state, run.name, plot("pose position", config, series, panel.position_view, size));
  trackItem("plot position");
  series.clear();
  for (int c = 3; c < 6; ++c) series.push_back({kPoseNames[c], traj.times, panel.pose_columns.values[c]});
  config.y_label = "orientation";
  config.y_unit = "deg";
  handlePlotClick(state, run.name, plot("pose orientation", config, series, panel.orientation_view, size));
  trackItem("plot orientation");

  const ActuatorTrajectory& a = run.analysis.actuators;
  const int n = static_cast<int>(a.position.cols());
  const auto rows = static_cast<std::size_t>(a.position.rows());
  if (n == 0 || rows != a.time.size()) return;
  const ActuatorRangeLimits limits = commonActuatorLimits(model);
  series.clear();
  for (int i = 0; i < n; ++i)
    series.push_back({"leg " + std::to_string(i + 1), a.time, std::span<const double>(a.position.col(i).data(), rows)});
  config.y_label = model.isRotary() ? "actuator angle" : "leg length";
  config.y_unit = model.actuatorUnit();
  if (limits.max > limits.min) {
    config.y_limit_low = limits.min;
    config.y_limit_high = limits.max;
  }
  fitToDataAndLimits(panel.actuator_view, series, config.y_limit_low, config.y_limit_high);
  handlePlotClick(state, run.name, plot("actuator positions", config, series, panel.actuator_view, size));
  trackItem("plot actuator positions");
  config.y_limit_low.reset();
  config.y_limit_high.reset();
  if (a.velocity.rows() == static_cast<Eigen::Index>(rows)) {
    series.clear();
    for (int i = 0; i < n; ++i)
      series.push_back(
          {"leg " + std::to_string(i + 1), a.time, std::span<const double>(a.velocity.col(i).data(), rows)});
    config.y_label = "actuator velocity";
    config.y_unit = model.isRotary() ? "rad/s" : "m/s";
    if (limits.max_velocity > 0.0) {
      config.y_limit_low = -limits.max_velocity;
      config.y_limit_high = limits.max_velocity;
    }
    fitToDataAndLimits(panel.velocity_view, series, config.y_limit_low, config.y_limit_high);
    handlePlotClick(state, run.name, plot("actuator velocities", config, series, panel.velocity_view, size));
    trackItem("plot actuator velocities");
  }
}

const TrajectorySpec* findSpec(const Project* project, const std::string& name) {
  if (!project) return nullptr;
  for (const auto& spec : project->trajectories)
    if (spec.name == name) return &spec;
  return nullptr;
}

void startBuild(workbench::AppState& state, TrajectoryPanelState& panel, const TrajectorySpec& spec) {
  auto project = state.document.project();
  const long revision = state.document.compiledRevision();
  auto feedback = panel.feedback;
  state.jobs.start(trajectoryJobName(spec.name), [project, spec, revision, feedback](workbench::JobControl& control) {
    return buildTrajectoryJob(project, spec, revision, feedback, control);
  });
}

// Sources a new trajectory can start from, with defaults that run on any platform (small motions about
// home); file sources start with a file name to fill in (docs/PROJECT_FORMAT.md, "trajectories").
const std::vector<std::pair<std::string, nlohmann::json>>& trajectoryTemplates() {
  static const std::vector<std::pair<std::string, nlohmann::json>> templates = {
      {"test signal: sine on z",
       {{"type", "test_signal"},
        {"signal", "sine"},
        {"axis", "z"},
        {"amplitude", 0.01},
        {"frequency", 0.5},
        {"duration", 10.0},
        {"rate", 200.0}}},
      {"test signal: chirp in roll",
       {{"type", "test_signal"},
        {"signal", "chirp"},
        {"axis", "roll"},
        {"amplitude_deg", 1.0},
        {"f0", 0.1},
        {"f1", 2.0},
        {"sweep_time", 20.0},
        {"duration", 20.0},
        {"rate", 200.0}}},
      {"breathing model",
       {{"type", "breathing_model"},
        {"amplitude", 0.01},
        {"period", 4.0},
        {"duration", 60.0},
        {"rate", 100.0},
        {"conditioning", nlohmann::json::array({{{"step", "scale_to_fit"}, {"margin", 0.1}}})}}},
      {"pose trace file (CSV)", {{"type", "pose_trace"}, {"file", "motion.csv"}}},
  };
  return templates;
}

// "New trajectory" (from a source template) and "Remove trajectory", each one undoable document edit.
void drawNewTrajectory(workbench::AppState& state, TrajectoryPanelState& panel) {
  std::vector<std::string> names;
  for (const auto& [name, json] : trajectoryTemplates()) names.push_back(name);
  panel.new_source = std::clamp(panel.new_source, 0, static_cast<int>(names.size()) - 1);
  ImGui::SetNextItemWidth(220);
  combo("source", &panel.new_source, names);
  ImGui::SameLine();
  if (button("New trajectory")) {
    nlohmann::json trajectory = trajectoryTemplates()[panel.new_source].second;
    TrajectoryPanelState* target = &panel;  // the panel state outlives the frame's commands
    state.queue("new trajectory", [trajectory, target](workbench::AppState& s) mutable {
      const nlohmann::json& doc = s.document.json();
      const nlohmann::json list = doc.value("trajectories", nlohmann::json::array());
      std::string name;
      for (int k = static_cast<int>(list.size()) + 1;; ++k) {
        name = "trajectory_" + std::to_string(k);
        if (std::none_of(list.begin(), list.end(), [&](const auto& t) { return t.value("name", "") == name; })) break;
      }
      trajectory["name"] = name;
      s.document.edit("new trajectory " + name, [&](nlohmann::json& d) { d["trajectories"].push_back(trajectory); });
      target->selected = static_cast<int>(s.document.json()["trajectories"].size()) - 1;
      s.log.info("added trajectory " + name + " (" + trajectory["type"].get<std::string>() + ")");
    });
  }
  const nlohmann::json& doc = state.document.json();
  if (!doc.contains("trajectories") || !doc["trajectories"].is_array() || doc["trajectories"].empty()) return;
  ImGui::SameLine();
  if (button("Remove trajectory")) {
    const int index = panel.selected;
    state.queue("remove trajectory", [index](workbench::AppState& s) {
      const nlohmann::json& list = s.document.json()["trajectories"];
      if (index < 0 || index >= static_cast<int>(list.size())) return;
      const std::string name = list[index].value("name", "?");
      s.document.edit("remove trajectory " + name,
                      [&](nlohmann::json& d) { d["trajectories"].erase(d["trajectories"].begin() + index); });
      // Jobs that use it no longer validate: the message names them and Ctrl+Z brings it back.
      s.log.info("removed trajectory " + name);
    });
  }
}

// The conditioning steps a trajectory can have, with the defaults a new one starts from
// (docs/PROJECT_FORMAT.md, "conditioning").
const std::vector<std::pair<std::string, nlohmann::json>>& conditioningTemplates() {
  static const std::vector<std::pair<std::string, nlohmann::json>> templates = {
      {"low_pass", {{"step", "low_pass"}, {"cutoff", 1.0}, {"order", 2}}},
      {"resample", {{"step", "resample"}, {"rate", 100.0}}},
      {"remove_mean", {{"step", "remove_mean"}}},
      {"remove_trend", {{"step", "remove_trend"}}},
      {"crop", {{"step", "crop"}, {"begin", 0.0}, {"end", 10.0}}},
      {"scale_to_fit", {{"step", "scale_to_fit"}, {"margin", 0.05}}},
  };
  return templates;
}

// Adds, removes and reorders conditioning steps and switches the joint plan on or off: each is one
// undoable edit of the document (the step's numbers are edited under Parameters).
void drawPipelineEditor(workbench::AppState& state, TrajectoryPanelState& panel, const nlohmann::json& trajectory) {
  const std::string base = "/trajectories/" + std::to_string(panel.selected);
  const nlohmann::json steps = trajectory.value("conditioning", nlohmann::json::array());
  const auto edit = [&](const std::string& label, std::function<void(nlohmann::json&)> change) {
    state.queue(label, [label, base, change](workbench::AppState& s) {
      s.document.edit(label, [&](nlohmann::json& d) {
        nlohmann::json& t = d.at(nlohmann::json::json_pointer(base));
        if (!t.contains("conditioning")) t["conditioning"] = nlohmann::json::array();
        change(t);
      });
    });
  };
  for (std::size_t k = 0; k < steps.size(); ++k) {
    ImGui::PushID(static_cast<int>(k));
    const std::string name = steps[k].value("step", std::string("?"));
    ImGui::Text("%zu. %s", k + 1, name.c_str());
    ImGui::SameLine(200);
    const std::string n = std::to_string(k + 1);
    ImGui::BeginDisabled(k == 0);
    const bool up = ImGui::Button("Up");
    trackItem("step " + n + " up");  // scripts: "Trajectory/step 2 up"
    if (up)
      edit("move conditioning step " + n + " up",
           [k](nlohmann::json& t) { std::swap(t["conditioning"][k], t["conditioning"][k - 1]); });
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(k + 1 == steps.size());
    const bool down = ImGui::Button("Down");
    trackItem("step " + n + " down");
    if (down)
      edit("move conditioning step " + n + " down",
           [k](nlohmann::json& t) { std::swap(t["conditioning"][k], t["conditioning"][k + 1]); });
    ImGui::EndDisabled();
    ImGui::SameLine();
    const bool remove = ImGui::Button("Remove");
    trackItem("step " + n + " remove");
    if (remove)
      edit("remove conditioning step " + n + " (" + name + ")",
           [k](nlohmann::json& t) { t["conditioning"].erase(t["conditioning"].begin() + static_cast<long>(k)); });
    ImGui::PopID();
  }
  if (steps.empty()) ImGui::TextDisabled("No conditioning steps: the source's poses are used as they are.");
  std::vector<std::string> names;
  for (const auto& [name, json] : conditioningTemplates()) names.push_back(name);
  ImGui::SetNextItemWidth(160);
  combo("new step", &panel.new_step, names);
  ImGui::SameLine();
  if (button("Add step")) {
    const nlohmann::json step =
        conditioningTemplates()[std::clamp(panel.new_step, 0, static_cast<int>(names.size()) - 1)].second;
    edit("add conditioning step " + step["step"].get<std::string>(),
         [step](nlohmann::json& t) { t["conditioning"].push_back(step); });
  }
  helpMarker(
      "Steps run in order after the source. Their numbers appear under Parameters; build again to see the effect.");
  const bool has_plan = trajectory.contains("joint_plan");
  bool plan = has_plan;
  if (checkbox("joint-space plan (paper 001)", &plan)) {
    if (plan)
      edit("add the joint plan", [](nlohmann::json& t) {
        t["joint_plan"] = {{"knot_interval", 0.1}, {"rate", 1000.0}};
      });
    else
      edit("remove the joint plan", [](nlohmann::json& t) { t.erase("joint_plan"); });
  }
  helpMarker("Cubic splines per actuator through IK knots every knot_interval seconds, sampled at rate Hz.");
}
}  // namespace

void fitToDataAndLimits(PlotView& view, std::span<const PlotSeries> series, std::optional<double> low,
                        std::optional<double> high) {
  if (!view.auto_fit) return;
  view = fitView(series);
  double lo = view.y_min, hi = view.y_max;
  if (low && std::isfinite(*low)) lo = std::min(lo, *low);
  if (high && std::isfinite(*high)) hi = std::max(hi, *high);
  if (lo < view.y_min || hi > view.y_max) {
    const double pad = 0.05 * (hi - lo);
    view.y_min = std::min(view.y_min, lo - pad);
    view.y_max = std::max(view.y_max, hi + pad);
  }
  view.auto_fit = false;
}

std::string formatRange(double from, double to) {
  char text[64];
  if (to > from)
    std::snprintf(text, sizeof text, "%.3f..%.3f", from, to);
  else
    std::snprintf(text, sizeof text, "%.3f", from);
  return text;
}

ActuatorRangeLimits commonActuatorLimits(const Model& model) {
  ActuatorRangeLimits out;
  bool first = true;
  for (const ActuatorLimits& l : model.actuator_limits) {
    if (l.max > l.min) {
      out.min = first ? l.min : std::max(out.min, l.min);
      out.max = first ? l.max : std::min(out.max, l.max);
      first = false;
    }
    if (l.max_velocity > 0.0)
      out.max_velocity = out.max_velocity > 0.0 ? std::min(out.max_velocity, l.max_velocity) : l.max_velocity;
  }
  return out;
}

workbench::JobFinish buildTrajectoryJob(std::shared_ptr<const Project> project, const TrajectorySpec& spec,
                                        long revision, std::shared_ptr<TrajectoryBuildFeedback> feedback,
                                        workbench::JobControl& control) {
  const std::string name = spec.name;
  try {
    if (auto missing = missingOptionalSource(spec)) {
      const std::string why = *missing;
      return [name, why, feedback](workbench::AppState& s) {
        s.log.warning(trajectoryJobName(name) + ": skipped, " + why);
        feedback->failed_name = name;
        feedback->error = "Skipped: " + why;
      };
    }
    control.setStatus("building");
    control.setProgress(0.05);
    BuiltTrajectory built = buildTrajectory(project->model, spec);
    control.setStatus("checking limits");
    control.setProgress(0.6);
    TrajectoryAnalysis analysis = analyzeTrajectory(project->model, built);
    control.setProgress(1.0);
    workbench::TrajectoryRun run{name, revision, std::move(built), std::move(analysis)};
    return [run = std::move(run), feedback](workbench::AppState& s) mutable {
      if (feedback->failed_name == run.name) feedback->failed_name.clear(), feedback->error.clear();
      const std::size_t violations = run.analysis.violations.size();
      const int samples = run.built.trajectory.sampleCount();
      const std::string name = run.name;
      auto& stored = s.trajectory_runs[name];
      stored = std::move(run);
      s.showMotion(workbench::trajectoryMotion(stored));
      s.log.info(trajectoryJobName(name) + ": " + std::to_string(samples) + " samples, " +
                 (violations == 0 ? std::string("within every limit")
                                  : std::to_string(violations) + " limit violation intervals"));
    };
  } catch (const std::exception& e) {
    const std::string message = e.what();
    return [name, message, feedback](workbench::AppState& s) {
      s.log.error(trajectoryJobName(name) + ": " + message);
      feedback->failed_name = name;
      feedback->error = message;
    };
  }
}

std::string trajectoryJobName(const std::string& trajectory) {
  return "trajectory " + trajectory;
}

std::string trajectoryParameterUnit(const std::string& key, const nlohmann::json& trajectory, bool rotary) {
  if (endsWith(key, "_deg")) return "deg";
  if (endsWith(key, "_hz") || key == "frequency" || key == "f0" || key == "f1" || key == "cutoff" || key == "rate")
    return "Hz";
  for (const char* k : {"duration", "sweep_time", "time", "ramp_time", "period", "begin", "end", "knot_interval",
                        "hold_before", "hold_after", "hold", "t", "t_end"})
    if (key == k) return "s";
  if (key == "speed") return "m/s";
  if (key == "acceleration") return "m/s^2";
  if (key == "jerk") return "m/s^3";
  if (key == "amplitude" || key == "offset" || key == "height" || key == "low" || key == "high" ||
      key == "start_height" || key == "position" || key == "move_to") {
    // An actuator test signal is in the actuator's unit; a pose axis signal in m (rotations use *_deg).
    if (trajectory.is_object() && trajectory.contains("actuator")) return rotary ? "rad" : "m";
    return "m";
  }
  return {};
}

std::string describeTrajectorySource(const TrajectorySpec& spec) {
  static const char* kAxes[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::string out = spec.type;
  if (const auto* t = std::get_if<TestSignalSourceSpec>(&spec.source)) {
    const char* signal = std::holds_alternative<SineSignal>(t->signal)    ? "sine"
                         : std::holds_alternative<ChirpSignal>(t->signal) ? "chirp"
                                                                          : "step";
    out += std::string(" ") + signal + " on ";
    out += t->target == TestSignalSourceSpec::Target::PoseAxis ? std::string(kAxes[std::clamp(t->index, 0, 5)])
                                                               : "actuator " + std::to_string(t->index + 1);
    char text[64];
    std::snprintf(text, sizeof text, ", %.4g s at %.4g Hz", t->sampling.duration, t->sampling.rate);
    out += text;
  } else if (const auto* l = std::get_if<LiftProfileSourceSpec>(&spec.source)) {
    if (l->paper002_test > 0) {
      char text[96];
      std::snprintf(text, sizeof text, ": paper 002 test %d, V%d = %.3g m/s%s", l->paper002_test,
                    l->paper002_speed_index, l->paper002_speed, l->loaded ? ", loaded" : "");
      out += text;
    }
  } else if (std::holds_alternative<BreathingSourceSpec>(spec.source)) {
    out += " (Lujan et al. model)";
  }
  const auto& file = trajectorySourceFile(spec);
  if (!file.empty()) out += " from " + file.string() + (spec.skip_if_missing ? " (skipped if missing)" : "");
  return out;
}

void updatePoseColumns(PoseColumns& columns, const std::vector<double>& times, const std::vector<Pose>& poses) {
  if (columns.source == times.data() && columns.samples == poses.size()) return;
  columns.source = times.data();
  columns.samples = poses.size();
  for (int c = 0; c < 6; ++c) {
    auto& v = columns.values[c];
    v.resize(poses.size());
    const double scale = c < 3 ? 1.0 : kDeg;
    for (std::size_t k = 0; k < poses.size(); ++k) v[k] = poses[k][c] * scale;
  }
}

void drawTrajectoryPanel(workbench::AppState& state, TrajectoryPanelState& panel) {
  auto project = state.document.project();
  const nlohmann::json& doc = state.document.json();
  drawNewTrajectory(state, panel);
  if (!doc.contains("trajectories") || !doc["trajectories"].is_array() || doc["trajectories"].empty()) {
    ImGui::TextDisabled("The project has no trajectories yet: add one above.");
    return;
  }
  const nlohmann::json& list = doc["trajectories"];
  std::vector<std::string> names;
  for (const auto& t : list)
    names.push_back(t.contains("name") && t["name"].is_string() ? t["name"].get<std::string>() : "(unnamed)");
  panel.selected = std::clamp(panel.selected, 0, static_cast<int>(names.size()) - 1);
  ImGui::SetNextItemWidth(260);
  combo("trajectory", &panel.selected, names);
  const std::string& name = names[panel.selected];
  const TrajectorySpec* spec = findSpec(project.get(), name);
  const bool running = state.jobs.isRunning(trajectoryJobName(name));
  ImGui::SameLine();
  ImGui::BeginDisabled(running || !spec);
  if (button("Build")) startBuild(state, panel, *spec);
  ImGui::EndDisabled();
  if (running) {
    for (const auto& job : state.jobs.running())
      if (job.name == trajectoryJobName(name)) {
        ImGui::SameLine();
        ImGui::ProgressBar(static_cast<float>(job.progress), {-1, 0}, job.status.c_str());
      }
  }
  if (!state.document.validationError().empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(toVec4(kErrorColour), "%s", state.document.validationError().c_str());
    ImGui::PopTextWrapPos();
  }
  if (!spec) {
    ImGui::TextColored(toVec4(kWarningColour), "\"%s\" is not in the compiled project (fix the document first).",
                       name.c_str());
  } else {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::Text("Source: %s", describeTrajectorySource(*spec).c_str());
    if (spec->conditioning.empty()) {
      ImGui::TextDisabled("No conditioning steps.");
    } else {
      std::string steps;
      for (std::size_t k = 0; k < spec->conditioning.size(); ++k)
        steps += (k ? ", then " : "") + describeConditioningStep(spec->conditioning[k]);
      ImGui::Text("Conditioning: %s", steps.c_str());
    }
    if (spec->joint_plan)
      ImGui::Text("Joint plan: knots every %.4g s, sampled at %.4g Hz (paper 001 planner)",
                  spec->joint_plan->knot_interval, spec->joint_plan->rate_hz);
    else
      ImGui::TextDisabled("No joint plan: the poses are used as they are.");
    ImGui::PopTextWrapPos();
  }
  if (panel.feedback->failed_name == name && !panel.feedback->error.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(toVec4(kErrorColour), "%s", panel.feedback->error.c_str());
    ImGui::PopTextWrapPos();
  }

  const bool rotary = project && project->model.isRotary();
  const bool parameters_open = ImGui::CollapsingHeader("Parameters");
  trackItem("Parameters");
  if (parameters_open) {
    ImGui::TextDisabled("Edited in the document (Ctrl+Z undoes a field); build again to see the change.");
    const std::string pointer = "/trajectories/" + std::to_string(panel.selected);
    drawValue(state, pointer, "trajectory", list[panel.selected], list[panel.selected], rotary);
  }
  const bool pipeline_open = ImGui::CollapsingHeader("Conditioning and planner");
  trackItem("Conditioning and planner");
  if (pipeline_open) drawPipelineEditor(state, panel, list[panel.selected]);

  auto run_it = state.trajectory_runs.find(name);
  if (run_it == state.trajectory_runs.end()) {
    ImGui::TextDisabled("Not built yet: Build samples it, checks every limit and plays it in the viewport.");
    return;
  }
  const workbench::TrajectoryRun& run = run_it->second;
  if (run.revision != state.document.compiledRevision())
    ImGui::TextColored(toVec4(kWarningColour), "Computed for an earlier version of the project: build again.");
  const auto& traj = run.built.trajectory;
  const TrajectoryAnalysis& analysis = run.analysis;
  ImGui::Text("%d samples over %.3f s (%.4g Hz%s)", traj.sampleCount(), traj.duration(), analysis.mean_rate_hz,
              analysis.uniform ? ", uniform" : ", not uniform");
  ImGui::Text("x %.4f..%.4f  y %.4f..%.4f  z %.4f..%.4f m", analysis.minimum[0], analysis.maximum[0],
              analysis.minimum[1], analysis.maximum[1], analysis.minimum[2], analysis.maximum[2]);
  ImGui::Text("roll %.2f..%.2f  pitch %.2f..%.2f  yaw %.2f..%.2f deg", analysis.minimum[3] * kDeg,
              analysis.maximum[3] * kDeg, analysis.minimum[4] * kDeg, analysis.maximum[4] * kDeg,
              analysis.minimum[5] * kDeg, analysis.maximum[5] * kDeg);
  if (run.built.fit_scale) ImGui::Text("Scaled to fit by %.4g", *run.built.fit_scale);
  for (const auto& note : run.built.notes) ImGui::BulletText("%s", note.c_str());
  if (ImGui::CollapsingHeader("Limit check", ImGuiTreeNodeFlags_DefaultOpen)) {
    drawViolations(state, name, analysis);
    if (project) drawSummary(project->model, analysis);
  }
  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextDisabled("Click a plot to move the timeline there; wheel zooms, drag pans, double-click fits.");
    if (project) drawPlots(state, panel, project->model, run);
  }
}

}  // namespace stewart::panels
