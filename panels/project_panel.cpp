#include "panels/project_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <filesystem>

#include "app/workbench/app_state.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

namespace {

// Paths under the working folder are shown relative to it (shorter, and the same on every machine).
std::string displayPath(const std::filesystem::path& path) {
  std::error_code ec;
  const auto relative = std::filesystem::relative(path, std::filesystem::current_path(), ec);
  if (ec || relative.empty() || *relative.begin() == "..") return path.string();
  return relative.string();
}

void openLater(workbench::AppState& state, const std::filesystem::path& path) {
  state.queue("open " + path.string(), [path](workbench::AppState& s) {
    s.requestDiscarding("open " + path.filename().string(), [path](workbench::AppState& a) { a.openProject(path); });
  });
}

// A small folder browser (Dear ImGui has no file dialog): sub-folders and
// project files of one folder; a file fills both path fields, a double-click opens it.
void drawBrowser(workbench::AppState& state, ProjectPanelState& panel) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (panel.browse_folder.empty()) panel.browse_folder = fs::current_path(ec).string();
  const fs::path folder = panel.browse_folder;
  ImGui::TextUnformatted(("Folder: " + folder.string()).c_str());
  if (button("Parent folder") && folder.has_parent_path()) panel.browse_folder = folder.parent_path().string();
  std::vector<fs::path> folders, files;
  for (const auto& entry : fs::directory_iterator(folder, fs::directory_options::skip_permission_denied, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    if (entry.is_directory(ec))
      folders.push_back(entry.path());
    else if (entry.path().extension() == ".json")
      files.push_back(entry.path());
  }
  if (ec) ImGui::TextColored(toVec4(kErrorColour), "%s: %s", folder.string().c_str(), ec.message().c_str());
  std::sort(folders.begin(), folders.end());
  std::sort(files.begin(), files.end());
  ImGui::BeginChild("browser", {0, 180}, true);
  for (const auto& f : folders) {
    if (ImGui::Selectable((f.filename().string() + "/").c_str())) panel.browse_folder = f.string();
    trackItem("browse " + f.filename().string() + "/");
  }
  for (const auto& f : files) {
    const bool chosen = panel.open_path == f.string();
    if (ImGui::Selectable(f.filename().string().c_str(), chosen, ImGuiSelectableFlags_AllowDoubleClick)) {
      panel.open_path = f.string();
      panel.save_as_path = f.string();
      if (ImGui::IsMouseDoubleClicked(0)) openLater(state, f);
    }
    trackItem("browse " + f.filename().string());
  }
  if (folders.empty() && files.empty()) ImGui::TextDisabled("(no folders or .json files here)");
  ImGui::EndChild();
}

// The last failed save, until a save succeeds: a read-only file is replaced
// only when the user says so here (or saved elsewhere with Save As).
void drawSaveFailure(workbench::AppState& state) {
  if (!state.save_failure) return;
  const workbench::AppState::SaveFailure& failure = *state.save_failure;
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextColored(toVec4(kErrorColour), "Not saved: %s", failure.message.c_str());
  ImGui::PopTextWrapPos();
  if (!failure.read_only) return;
  if (button("Replace the read-only file")) {
    const std::filesystem::path path = failure.path;
    state.queue("save over a read-only file", [path](workbench::AppState& s) {
      if (path == s.document.path())
        s.save(true);
      else
        s.saveAs(path, true);
    });
  }
  ImGui::SameLine();
  ImGui::TextDisabled("or choose another file with Save As");
}

}  // namespace

void drawProjectPanel(workbench::AppState& state, ProjectPanelState& panel) {
  const auto& doc = state.document;
  ImGui::Text("File: %s%s%s", doc.path().empty() ? "(not saved yet)" : displayPath(doc.path()).c_str(),
              state.document_read_only ? "  (read-only)" : "", doc.dirty() ? "  * unsaved changes" : "");
  if (button("New")) {
    state.queue("new", [](workbench::AppState& s) {
      s.requestDiscarding("start a new project", [](workbench::AppState& a) { a.newProject(); });
    });
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(doc.path().empty() || !doc.dirty());
  if (button("Save")) state.queue("save", [](workbench::AppState& s) { s.save(); });
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!doc.canUndo());
  if (button("Undo")) state.queueUndo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!doc.canRedo());
  if (button("Redo")) state.queueRedo();
  ImGui::EndDisabled();

  ImGui::Spacing();
  ImGui::SetNextItemWidth(-190);
  if (panel.focus_open) ImGui::SetKeyboardFocusHere(), panel.focus_open = false;
  inputText("##open path", &panel.open_path);
  ImGui::SameLine();
  if (button("Open") && !panel.open_path.empty()) openLater(state, panel.open_path);
  ImGui::SameLine();
  if (button(panel.browsing ? "Hide##browser" : "Browse...")) panel.browsing = !panel.browsing;
  ImGui::SetNextItemWidth(-190);
  if (panel.focus_save_as) ImGui::SetKeyboardFocusHere(), panel.focus_save_as = false;
  inputText("##save as path", &panel.save_as_path);
  ImGui::SameLine();
  if (button("Save As") && !panel.save_as_path.empty()) {
    const std::filesystem::path path = panel.save_as_path;
    state.queue("save as", [path](workbench::AppState& s) { s.saveAs(path); });
  }
  drawSaveFailure(state);
  ImGui::TextDisabled("Type a path (absolute, or relative to the folder the GUI started in) or browse.");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", std::filesystem::current_path().string().c_str());
  if (panel.browsing) drawBrowser(state, panel);

  if (!doc.validationError().empty()) {
    ImGui::Separator();
    ImGui::TextColored(toVec4(kErrorColour), "Validation");
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(toVec4(kErrorColour), "%s", doc.validationError().c_str());
    ImGui::PopTextWrapPos();
    ImGui::TextDisabled("The viewport and the runs use the last valid version until this is fixed.");
  }

  ImGui::Separator();
  if (auto project = doc.project()) {
    ImGui::Text("Name: %s", project->name.c_str());
    ImGui::Text("Family: %s, %d legs, %d serial axes", familyName(project->model.family), project->model.legCount(),
                static_cast<int>(project->model.serial_axes.size()));
    ImGui::Text("%d trajectories, %d load cases, %d jobs", static_cast<int>(project->trajectories.size()),
                static_cast<int>(project->load_cases.size()), static_cast<int>(project->jobs.size()));
    if (!project->description.empty()) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextDisabled("%s", project->description.c_str());
      ImGui::PopTextWrapPos();
    }
  }

  ImGui::Separator();
  ImGui::TextUnformatted("Recent files");
  if (state.recent.paths().empty()) ImGui::TextDisabled("(none yet)");
  for (const auto& path : state.recent.paths()) {
    ImGui::PushID(path.string().c_str());
    if (ImGui::Selectable(displayPath(path).c_str())) openLater(state, path);
    trackItem("recent " + path.filename().string());
    ImGui::PopID();
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Example projects");
  const std::filesystem::path examples = "projects";
  std::error_code ec;
  if (std::filesystem::is_directory(examples, ec)) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(examples, ec))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      if (ImGui::Selectable(file.string().c_str())) openLater(state, file);
      trackItem("example " + file.filename().string());
    }
  } else {
    ImGui::TextDisabled("(run from the repository to list projects/)");
  }
}

}  // namespace stewart::panels
