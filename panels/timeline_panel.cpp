#include "panels/timeline_panel.hpp"

#include <imgui.h>

#include <algorithm>

#include "app/workbench/app_state.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

void drawTimelinePanel(workbench::AppState& state, TimelinePanelState& panel) {
  if (state.motions.empty()) {
    ImGui::TextDisabled("Nothing to play yet: build a trajectory, run a simulation or an optimisation.");
    ImGui::TextDisabled("The viewport shows the platform at home.");
    return;
  }
  std::vector<std::string> names;
  for (const auto& m : state.motions) names.push_back(m.name);
  int selected = std::max(0, state.selected_motion);
  ImGui::SetNextItemWidth(260);
  if (combo("motion", &selected, names)) {
    state.queue("select motion", [selected](workbench::AppState& s) {
      s.selected_motion = selected;
      s.timeline.time = s.motions[selected].startTime();
    });
  }
  const workbench::Motion* motion = state.selectedMotion();
  if (!motion) return;
  ImGui::SameLine();
  if (button(state.timeline.playing ? "Pause" : "Play"))
    state.queue("play/pause", [](workbench::AppState& s) { s.timeline.playing = !s.timeline.playing; });
  ImGui::SameLine();
  if (button("Start"))
    state.queue("rewind", [](workbench::AppState& s) {
      if (auto* m = s.selectedMotion()) s.timeline.time = m->startTime();
    });
  ImGui::SameLine();
  if (button("Step"))
    state.queue("step", [](workbench::AppState& s) {
      if (auto* m = s.selectedMotion()) {
        const int i = std::min(m->sampleAt(s.timeline.time) + 1, static_cast<int>(m->times.size()) - 1);
        s.timeline.playing = false;
        s.timeline.time = m->times[i];
      }
    });
  ImGui::SameLine();
  static const std::vector<std::string> speeds = {"0.1x", "0.25x", "0.5x", "1x", "2x", "5x"};
  static const double speed_values[] = {0.1, 0.25, 0.5, 1.0, 2.0, 5.0};
  ImGui::SetNextItemWidth(70);
  if (combo("speed", &panel.speed_index, speeds)) {
    const double speed = speed_values[panel.speed_index];
    state.queue("speed", [speed](workbench::AppState& s) { s.timeline.speed = speed; });
  }
  ImGui::SameLine();
  bool loop = state.timeline.loop;
  if (checkbox("loop", &loop)) state.queue("loop", [loop](workbench::AppState& s) { s.timeline.loop = loop; });

  double t = state.timeline.time;
  ImGui::SetNextItemWidth(-90);
  if (sliderDouble("##time", &t, motion->startTime(), motion->endTime(), "t = %.3f s"))
    state.queue("scrub", [t](workbench::AppState& s) { s.timeline.time = t; });
  ImGui::SameLine();
  ImGui::Text("/ %.2f s", motion->endTime());
  const auto sceneState = motion->stateAt(state.timeline.time, 0.0);
  const auto& p = sceneState.pose;
  ImGui::TextDisabled("x %.4f  y %.4f  z %.4f m   roll %.3f  pitch %.3f  yaw %.3f deg", p[0], p[1], p[2],
                      p[3] * 57.29577951308232, p[4] * 57.29577951308232, p[5] * 57.29577951308232);
}

}  // namespace stewart::panels
