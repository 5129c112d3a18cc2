#include "panels/geometry_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/workbench/app_state.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/workspace.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

namespace {

constexpr double kDeg = kDegPerRad;

// Draws one JSON value of the platform section; objects and arrays of objects recurse.
void drawValue(workbench::AppState& state, const std::string& pointer, const std::string& key,
               const std::string& parent, const nlohmann::json& value, bool rotary) {
  if (key == "note") return drawNote(value);
  const std::string unit = parameterUnit(key, parent, rotary);
  if (value.is_number()) {
    documentNumber(state, key.c_str(), pointer, unit.c_str());
  } else if (value.is_boolean()) {
    bool b = value.get<bool>();
    if (checkbox((key + "##" + pointer).c_str(), &b)) state.queueSetValue(pointer, b);
  } else if (value.is_string()) {
    ImGui::Text("%s: %s", key.c_str(), value.get<std::string>().c_str());
  } else if (value.is_array() && !value.empty() && value.front().is_number()) {
    ImGui::TextUnformatted(key.c_str());
    ImGui::Indent();
    const char* axis_names[] = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string label = value.size() <= 6 ? axis_names[i] : std::to_string(i);
      documentArrayNumber(state, (label + "##" + std::to_string(i)).c_str(), pointer, static_cast<int>(i),
                          unit.c_str());
      if (i + 1 < value.size() && value.size() <= 3) ImGui::SameLine();
    }
    ImGui::Unindent();
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      const auto& item = value[i];
      const std::string title = item.is_object() && item.contains("name") && item["name"].is_string()
                                    ? item["name"].get<std::string>()
                                    : key + " " + std::to_string(i + 1);
      if (ImGui::TreeNodeEx((title + "##" + pointer + std::to_string(i)).c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
        drawValue(state, pointer + "/" + std::to_string(i), key, key, item, rotary);
        ImGui::TreePop();
      }
    }
  } else if (value.is_object()) {
    for (const auto& [child_key, child] : value.items()) {
      const std::string child_pointer = pointer + "/" + child_key;
      if (child.is_object() && child_key != "note") {
        if (ImGui::TreeNodeEx((child_key + "##" + child_pointer).c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
          drawValue(state, child_pointer, child_key, key, child, rotary);
          ImGui::TreePop();
        }
      } else {
        drawValue(state, child_pointer, child_key, key, child, rotary);
      }
    }
  }
}

// The colour of a remaining margin fraction, like the viewport's limit colouring.
ImVec4 marginColour(double fraction) {
  if (!std::isfinite(fraction)) return {0.5f, 0.5f, 0.5f, 1.0f};
  if (fraction <= 0.0) return toVec4(kErrorColour);
  if (fraction < 0.25) return toVec4(kWarningColour);
  return toVec4(kOkColour);
}

void drawMargins(const workbench::AppState& state, const Project& project) {
  const Model& model = project.model;
  const SceneState scene_state = state.currentSceneState();
  const Pose& pose = scene_state.pose;
  ImGui::Text("At the pose shown: x %.4f y %.4f z %.4f m, roll %.2f pitch %.2f yaw %.2f deg", pose[0], pose[1], pose[2],
              pose[3] * kDeg, pose[4] * kDeg, pose[5] * kDeg);
  const IkResult ik = inverseKinematics(model, pose, scene_state.axis_angles);
  VecN lower(model.legCount()), upper(model.legCount());
  if (ik.reachable) jointConeAngles(model, pose, ik.actuators, lower, upper);
  const bool rotary = model.isRotary();
  const double scale = rotary ? kDeg : 1.0;
  const char* unit = rotary ? "deg" : "m";
  if (ImGui::BeginTable("margins", 5,
                        ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("leg");
    ImGui::TableSetupColumn(rotary ? "angle [deg]" : "length [m]");
    ImGui::TableSetupColumn("range margin");
    ImGui::TableSetupColumn("lower cone [deg]");
    ImGui::TableSetupColumn("upper cone [deg]");
    ImGui::TableHeadersRow();
    for (int i = 0; i < model.legCount(); ++i) {
      const auto& limits = model.actuator_limits[i];
      const double q = ik.actuators[i];
      const double margin = positionMarginFraction(limits, q);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%d", i + 1);
      ImGui::TableNextColumn();
      ImGui::Text("%.4f (%.3g..%.3g)", q * scale, limits.min * scale, limits.max * scale);
      ImGui::TableNextColumn();
      ImGui::TextColored(marginColour(margin), std::isfinite(margin) ? "%.0f %%" : "cannot close", margin * 100.0);
      const auto cone = [&](double angle, double max) {
        ImGui::TableNextColumn();
        const double left = max > 0.0 ? 1.0 - angle / max : 1.0;
        if (max > 0.0)
          ImGui::TextColored(marginColour(left), "%.1f / %.0f", angle * kDeg, max * kDeg);
        else
          ImGui::Text("%.1f (no limit)", angle * kDeg);
      };
      cone(ik.reachable ? lower[i] : NAN, model.joint_limits.lower_cone_max);
      cone(ik.reachable ? upper[i] : NAN, model.joint_limits.upper_cone_max);
    }
    ImGui::EndTable();
  }
  (void)unit;
  for (std::size_t k = 0; k < model.serial_axes.size(); ++k) {
    const auto& axis = model.serial_axes[k];
    const double angle = k < scene_state.axis_angles.size() ? scene_state.axis_angles[k] : 0.0;
    if (axis.endless)
      ImGui::Text("%s: %.1f deg (endless)", axis.name.c_str(), angle * kDeg);
    else
      ImGui::Text("%s: %.1f deg in %.1f..%.1f deg", axis.name.c_str(), angle * kDeg, axis.min * kDeg, axis.max * kDeg);
  }
  if (ik.violations.empty() && ik.reachable) {
    ImGui::TextColored(toVec4(kOkColour), "Every limit holds at this pose.");
  } else {
    for (const auto& v : ik.violations) ImGui::TextColored(toVec4(kErrorColour), "%s", v.describe().c_str());
  }
  if (ik.reachable) {
    const JacobianReport jac = analyzeJacobian(model, pose);
    ImGui::Text("Jacobian condition number %.3g (homogenised by %.3g m); parallel proximity %.3f, serial %.3f",
                jac.condition_number, model.characteristic_length, jac.parallel_proximity, jac.serial_proximity);
    helpMarker("1 / condition and the proximities: 1 = isotropic, 0 = singular.");
  }
}

void drawWorkspace(workbench::AppState& state, GeometryPanelState& panel) {
  ImGui::SetNextItemWidth(120);
  inputInt("samples per axis", &panel.workspace_samples);
  panel.workspace_samples = std::clamp(panel.workspace_samples, 5, 61);
  ImGui::SameLine();
  const bool running = state.jobs.isRunning("workspace");
  ImGui::BeginDisabled(running);
  if (button("Compute workspace")) {
    auto shared = state.document.project();
    const long revision = state.document.compiledRevision();
    const int samples = panel.workspace_samples;
    state.jobs.start("workspace", [shared, revision, samples](workbench::JobControl& control) -> workbench::JobFinish {
      const Vec3 rpy = shared->model.home.tail<3>();
      const WorkspaceGrid grid = automaticPositionGrid(shared->model, rpy, samples);
      auto result = positionWorkspace(shared->model, rpy, grid, [&](double f) { control.setProgress(f); });
      return [result = std::move(result), revision](workbench::AppState& s) {
        s.workspace = workbench::WorkspaceRun{revision, std::move(result)};
      };
    });
  }
  ImGui::EndDisabled();
  if (!state.workspace) {
    ImGui::TextDisabled("Reachable positions at the home orientation, on a grid around home.");
    return;
  }
  const WorkspaceResult& w = state.workspace->result;
  if (state.workspace->revision != state.document.compiledRevision())
    ImGui::TextColored(toVec4(kWarningColour), "Computed for an earlier version of the geometry.");
  ImGui::Text("Volume %.4g m^3 (%lld of %lld points reachable)", w.measure, static_cast<long long>(w.reachable_count),
              static_cast<long long>(w.reachable.size()));
  if (w.reachable_count > 0)
    ImGui::Text("x %.3f..%.3f  y %.3f..%.3f  z %.3f..%.3f m", w.reachable_lower[0], w.reachable_upper[0],
                w.reachable_lower[1], w.reachable_upper[1], w.reachable_lower[2], w.reachable_upper[2]);
  // Top (x-y) and side (x-z) projections of the reachable points.
  const auto& n = w.grid.counts;
  const float cell = std::max(2.0f, 180.0f / static_cast<float>(std::max(n[0], std::max(n[1], n[2]))));
  for (int view = 0; view < 2; ++view) {
    const int rows = view == 0 ? n[1] : n[2];
    ImGui::BeginGroup();
    ImGui::TextUnformatted(view == 0 ? "top view (x right, y up)" : "side view (x right, z up)");
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRect(origin, {origin.x + n[0] * cell, origin.y + rows * cell}, IM_COL32(120, 120, 120, 255));
    for (int i = 0; i < n[0]; ++i)
      for (int r = 0; r < rows; ++r) {
        bool any = false;
        const int depth = view == 0 ? n[2] : n[1];
        for (int d = 0; d < depth && !any; ++d)
          any = view == 0 ? w.reachable[w.index(i, r, d)] : w.reachable[w.index(i, d, r)];
        if (!any) continue;
        const float y0 = origin.y + (rows - 1 - r) * cell;
        draw->AddRectFilled({origin.x + i * cell, y0}, {origin.x + (i + 1) * cell, y0 + cell},
                            IM_COL32(60, 150, 90, 255));
      }
    ImGui::Dummy({n[0] * cell, rows * cell});
    ImGui::EndGroup();
    if (view == 0) ImGui::SameLine(0, 20);
  }
}

}  // namespace

std::string parameterUnit(const std::string& key, const std::string& parent, bool rotary) {
  if (endsWith(key, "_rpm")) return "rpm";
  if (key == "max_velocity_deg") return "deg/s";
  if (key == "max_acceleration_deg") return "deg/s^2";
  if (endsWith(key, "_deg")) return "deg";
  if (key == "mass") return "kg";
  if (key == "inertia" || key == "motor_inertia" || key == "gear_inertia") return "kg m^2";
  if (endsWith(key, "_radius") || endsWith(key, "_height") || endsWith(key, "_length") || key == "com" ||
      key == "com_distance" || key == "position")
    return "m";
  if (key == "max_force") return rotary ? "N m" : "N";
  if (endsWith(key, "_torque")) return "N m";
  if (endsWith(key, "_viscous")) return "N m s/rad";
  if (endsWith(key, "_time")) return "s";
  if (parent == "actuators") {
    if (key == "min" || key == "max") return rotary ? "rad" : "m";
    if (key == "max_velocity") return rotary ? "rad/s" : "m/s";
    if (key == "max_acceleration") return rotary ? "rad/s^2" : "m/s^2";
  }
  if (key == "max_velocity") return "rad/s";
  if (key == "max_acceleration") return "rad/s^2";
  if (key == "gear_ratio" || key == "efficiency") return "1";
  return {};
}

void drawGeometryPanel(workbench::AppState& state, GeometryPanelState& panel) {
  auto project = state.document.project();
  const nlohmann::json& doc = state.document.json();
  if (!doc.contains("platform") || !doc["platform"].is_object()) {
    ImGui::TextColored(toVec4(kErrorColour), "The document has no \"platform\" object.");
    return;
  }
  const bool rotary = project && project->model.isRotary();
  if (!state.document.validationError().empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(toVec4(kErrorColour), "%s", state.document.validationError().c_str());
    ImGui::PopTextWrapPos();
  }
  if (project && ImGui::CollapsingHeader("Limit margins and Jacobian", ImGuiTreeNodeFlags_DefaultOpen))
    drawMargins(state, *project);
  if (project && ImGui::CollapsingHeader("Workspace")) drawWorkspace(state, panel);
  if (ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextDisabled("SI units unless the key says _deg; values apply as you type (Ctrl+Z undoes a field).");
    for (const auto& [key, value] : doc["platform"].items()) {
      const std::string pointer = "/platform/" + key;
      if (value.is_object() || (value.is_array() && !value.empty() && value.front().is_object())) {
        if (ImGui::TreeNodeEx((key + "##" + pointer).c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
          drawValue(state, pointer, key, "platform", value, rotary);
          ImGui::TreePop();
        }
      } else {
        drawValue(state, pointer, key, "platform", value, rotary);
      }
    }
  }
}

}  // namespace stewart::panels
