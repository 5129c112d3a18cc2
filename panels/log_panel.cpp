#include "panels/log_panel.hpp"

#include <imgui.h>

#include "app/workbench/app_state.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

void drawLogPanel(workbench::AppState& state, LogPanelState& panel) {
  using workbench::LogLevel;
  const auto entries = state.log.entries();
  checkbox("info", &panel.show_info);
  ImGui::SameLine();
  checkbox("warnings", &panel.show_warnings);
  ImGui::SameLine();
  checkbox("errors", &panel.show_errors);
  ImGui::SameLine();
  checkbox("follow", &panel.follow);
  ImGui::SameLine();
  ImGui::TextDisabled("%zu messages, %d warnings, %d errors", entries.size(), state.log.count(LogLevel::Warning),
                      state.log.count(LogLevel::Error));
  ImGui::Separator();
  ImGui::BeginChild("log lines", {0, 0}, false, ImGuiWindowFlags_HorizontalScrollbar);
  for (const auto& entry : entries) {
    const bool shown = (entry.level == LogLevel::Info && panel.show_info) ||
                       (entry.level == LogLevel::Warning && panel.show_warnings) ||
                       (entry.level == LogLevel::Error && panel.show_errors);
    if (!shown) continue;
    const ImU32 colour = entry.level == LogLevel::Error     ? kErrorColour
                         : entry.level == LogLevel::Warning ? kWarningColour
                                                            : ImGui::GetColorU32(ImGuiCol_Text);
    ImGui::TextDisabled("%8.2f s", entry.seconds);
    ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextUnformatted((std::string(entry.level == LogLevel::Info ? "" : workbench::logLevelName(entry.level)) +
                            (entry.level == LogLevel::Info ? "" : ": ") + entry.text)
                               .c_str());
    ImGui::PopStyleColor();
  }
  if (panel.follow && ImGui::GetScrollY() < ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
  ImGui::EndChild();
}

}  // namespace stewart::panels
