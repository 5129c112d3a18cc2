#include "panels/compare_panel.hpp"

#include <imgui.h>

#include <cmath>
#include <filesystem>

#include "app/workbench/app_state.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

namespace {

// Cheap jobs are selected by default; optimisations and studies take long, renders have no figures.
bool selectedByDefault(const JobSpec& job) {
  return job.kind == "workspace" || job.kind == "trajectory" || job.kind == "simulate" || job.kind == "ik";
}

void chooseSecondDesign(workbench::AppState& state, ComparePanelState& panel) {
  if (button("Freeze current as variant")) {
    state.queue("freeze variant", [](workbench::AppState& s) {
      if (!s.document.project()) return;
      s.comparison = workbench::ComparisonDesign{
          "variant of " + s.document.displayName() + " (rev " + std::to_string(s.document.revision()) + ")",
          s.document.project(), std::nullopt};
      s.log.info("froze the current design as " + s.comparison->label + ": edit it and compare");
    });
  }
  helpMarker("Keeps the design as it is now as design B; edit the geometry (design A) and press Compare.");
  ImGui::SetNextItemWidth(-160);
  inputText("##other path", &panel.other_path);
  ImGui::SameLine();
  if (button("Load design B") && !panel.other_path.empty()) {
    const std::string path = panel.other_path;
    state.queue("load design B", [path](workbench::AppState& s) {
      try {
        auto project = std::make_shared<Project>(loadProject(path));
        s.comparison =
            workbench::ComparisonDesign{std::filesystem::path(path).filename().string(), project, std::nullopt};
        s.log.info("design B: " + path);
      } catch (const std::exception& e) {
        s.log.error("cannot load design B: " + std::string(e.what()));
      }
    });
  }
  if (state.comparison) {
    ImGui::SameLine();
    if (button("Clear")) state.queue("clear design B", [](workbench::AppState& s) { s.comparison.reset(); });
  }
}

void drawJobChoice(workbench::AppState& state, ComparePanelState& panel, const Project& a) {
  if (ImGui::TreeNode("Jobs to run for both designs")) {
    for (const JobSpec& job : a.jobs) {
      if (job.kind == "render") continue;
      auto it = panel.selected_jobs.find(job.name);
      bool on = it == panel.selected_jobs.end() ? selectedByDefault(job) : it->second;
      if (checkbox((job.name + " (" + job.kind + ")##" + job.name).c_str(), &on)) panel.selected_jobs[job.name] = on;
    }
    ImGui::TreePop();
  }
  std::vector<std::string> names;
  for (const JobSpec& job : a.jobs) {
    if (job.kind == "render") continue;
    auto it = panel.selected_jobs.find(job.name);
    if (it == panel.selected_jobs.end() ? selectedByDefault(job) : it->second) names.push_back(job.name);
  }
  const bool running = state.jobs.isRunning("compare designs");
  ImGui::BeginDisabled(running || names.empty() || !state.comparison);
  if (button("Compare")) {
    auto project_a = state.document.project();
    auto project_b = state.comparison->project;
    const std::string a_label = "A: " + state.document.displayName();
    const std::string b_label = "B: " + state.comparison->label;
    const long revision = state.document.compiledRevision();
    const auto work_dir = workbench::stateDirectory() / "compare";
    state.jobs.start("compare designs", [=](workbench::JobControl& control) -> workbench::JobFinish {
      auto table = workbench::compareDesigns(*project_a, a_label, *project_b, b_label, names, work_dir, &control);
      table.revision = revision;
      return [table = std::move(table), project_b](workbench::AppState& s) {
        int key_figures = 0;
        for (const auto& row : table.rows) key_figures += row.key_figure ? 1 : 0;
        s.log.info("compared " + table.a_label + " with " + table.b_label + ": " + std::to_string(table.rows.size()) +
                   " figures, " + std::to_string(key_figures) + " key figures");
        for (const auto& m : table.messages) s.log.warning("compare: " + m);
        if (s.comparison && s.comparison->project == project_b) s.comparison->table = table;
      };
    });
  }
  ImGui::EndDisabled();
  if (running) {
    ImGui::SameLine();
    for (const auto& job : state.jobs.running())
      if (job.name == "compare designs") {
        ImGui::ProgressBar(static_cast<float>(job.progress), {200, 0});
        ImGui::SameLine();
        if (button("Cancel")) state.jobs.cancel(job.id);
      }
  }
}

std::string formatNumber(std::optional<double> v) {
  if (!v) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.5g", *v);
  return text;
}

void drawTable(const workbench::ComparisonTable& table, ComparePanelState& panel, long revision) {
  if (table.revision != revision)
    ImGui::TextColored(toVec4(kWarningColour), "Design A changed since this comparison: press Compare again.");
  checkbox("key figures only", &panel.key_figures_only);
  for (const auto& m : table.messages) ImGui::TextColored(toVec4(kWarningColour), "%s", m.c_str());
  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_Resizable;
  if (!ImGui::BeginTable("comparison", 6, flags, {0, 0})) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("job", ImGuiTableColumnFlags_WidthStretch, 1.3f);
  ImGui::TableSetupColumn("figure [unit]", ImGuiTableColumnFlags_WidthStretch, 2.6f);
  ImGui::TableSetupColumn(table.a_label.c_str());
  ImGui::TableSetupColumn(table.b_label.c_str());
  ImGui::TableSetupColumn("B - A");
  ImGui::TableSetupColumn("B / A - 1");
  ImGui::TableHeadersRow();
  for (const auto& row : table.rows) {
    if (panel.key_figures_only && !row.key_figure) continue;
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(row.job.c_str());
    ImGui::TableNextColumn();
    const std::string figure = row.key + (row.unit.empty() ? "" : " [" + row.unit + "]");
    if (row.key_figure)
      ImGui::TextColored({0.1f, 0.3f, 0.7f, 1.0f}, "%s", figure.c_str());
    else
      ImGui::TextUnformatted(figure.c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(formatNumber(row.a).c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(formatNumber(row.b).c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(formatNumber(row.difference()).c_str());
    ImGui::TableNextColumn();
    if (const auto rel = row.relative())
      ImGui::Text("%+.2f %%", *rel * 100.0);
    else
      ImGui::TextDisabled("-");
  }
  ImGui::EndTable();
}

}  // namespace

void drawComparePanel(workbench::AppState& state, ComparePanelState& panel) {
  auto project = state.document.project();
  if (!project) {
    ImGui::TextDisabled("Open a project first.");
    return;
  }
  chooseSecondDesign(state, panel);
  ImGui::Separator();
  if (!state.comparison) {
    ImGui::TextDisabled("Design B: none. Freeze the current design as a variant, or load another project file.");
    return;
  }
  const Model& b = state.comparison->project->model;
  ImGui::Text("A: %s (%s, %d legs)   B: %s (%s, %d legs), drawn as a blue ghost in the viewport",
              state.document.displayName().c_str(), familyName(project->model.family), project->model.legCount(),
              state.comparison->label.c_str(), familyName(b.family), b.legCount());
  drawJobChoice(state, panel, *project);
  ImGui::Separator();
  if (state.comparison->table)
    drawTable(*state.comparison->table, panel, state.document.compiledRevision());
  else
    ImGui::TextDisabled("Press Compare to run the selected jobs for both designs.");
}

}  // namespace stewart::panels
