#include "panels/render_panel.hpp"

#include <imgui.h>

#include <filesystem>

#include "app/media/trajectory_video.hpp"
#include "app/render/image.hpp"
#include "app/render/offscreen_renderer.hpp"
#include "app/workbench/app_state.hpp"
#include "engine/plot/simulation_charts.hpp"
#include "engine/plot/trajectory_charts.hpp"
#include "engine/scene/scene_builder.hpp"
#include "panels/widgets.hpp"

namespace stewart::panels {

namespace {

namespace fs = std::filesystem;

// Thrown from a progress callback to stop a render the user cancelled.
struct Cancelled {};

std::vector<std::string> cameraChoices(const Project& project) {
  std::vector<std::string> names = {"viewport camera"};
  for (const auto& preset : cameraPresetNames()) names.push_back(preset);
  for (const auto& camera : project.cameras) names.push_back(camera.name);
  return names;
}

Camera chosenCamera(const Project& project, int index, const Camera* viewport_camera) {
  if (index == 0 && viewport_camera) return *viewport_camera;
  const auto names = cameraChoices(project);
  return findCamera(project, names.at(std::max(1, index)));
}

void drawVideoSection(workbench::AppState& state, RenderPanelState& panel,
                      const std::shared_ptr<const Project>& project, const Camera* viewport_camera) {
  if (project->trajectories.empty()) {
    ImGui::TextDisabled("The project has no trajectories to render.");
    return;
  }
  std::vector<std::string> names;
  for (const auto& t : project->trajectories) names.push_back(t.name);
  panel.trajectory = std::clamp(panel.trajectory, 0, static_cast<int>(names.size()) - 1);
  ImGui::SetNextItemWidth(260);
  combo("trajectory", &panel.trajectory, names);
  if (!panel.output_edited) panel.output = "results/" + names[panel.trajectory] + ".mp4";
  ImGui::TextUnformatted("Output: name.mp4 (video), name.png (one frame) or a folder (numbered frames)");
  ImGui::SetNextItemWidth(-1);
  if (inputText("##output", &panel.output)) panel.output_edited = true;
  ImGui::SetNextItemWidth(90);
  inputInt("width [px]", &panel.width);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  inputInt("height [px]", &panel.height);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  inputInt("fps", &panel.fps);
  panel.width = std::clamp(panel.width, 16, 7680);
  panel.height = std::clamp(panel.height, 16, 4320);
  panel.fps = std::clamp(panel.fps, 1, 240);
  const auto cameras = cameraChoices(*project);
  panel.camera = std::clamp(panel.camera, 0, static_cast<int>(cameras.size()) - 1);
  ImGui::SetNextItemWidth(200);
  combo("camera", &panel.camera, cameras);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(120);
  combo("limit colours", &panel.colouring, {"none", "position", "velocity", "worst"});
  ImGui::SetNextItemWidth(90);
  inputDouble("trail [s]", &panel.trail_s, "%.2f");
  panel.trail_s = std::max(0.0, panel.trail_s);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  inputDouble("from [s]", &panel.from_s, "%.3f");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  inputDouble("to [s]", &panel.to_s, "%.3f");
  helpMarker("The time window to render; to = 0 renders to the end of the trajectory.");

  const std::string job_name = "render " + names[panel.trajectory];
  const bool running = state.jobs.isRunning(job_name);
  ImGui::BeginDisabled(running);
  if (button("Render")) {
    media::RenderSettings settings;
    settings.width = panel.width;
    settings.height = panel.height;
    settings.fps = panel.fps;
    settings.camera = chosenCamera(*project, panel.camera, viewport_camera);
    settings.colouring = static_cast<LimitColouring>(panel.colouring);
    settings.trail = panel.trail_s;
    settings.video.fps = panel.fps;
    if (panel.from_s > 0.0) settings.from = panel.from_s;
    if (panel.to_s > 0.0) settings.to = panel.to_s;
    const TrajectorySpec spec = project->trajectories[panel.trajectory];
    const fs::path out = panel.output;
    state.jobs.start(job_name, [project, spec, settings, out](workbench::JobControl& control) -> workbench::JobFinish {
      media::checkRenderOutput(*project, out, "render output");  // never over the project or a device
      const BuiltTrajectory built = buildTrajectory(project->model, spec);
      const TrajectoryAnalysis analysis = analyzeTrajectory(project->model, built);
      if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
      media::RenderReport report;
      try {
        report = media::renderTrajectory(project->model, built, analysis, settings, out, [&](double f) {
          control.setProgress(f);
          if (control.cancelled()) throw Cancelled{};
        });
      } catch (const Cancelled&) {
        return [out](workbench::AppState& s) { s.log.warning("render cancelled; " + out.string() + " not written"); };
      }
      return [report, out](workbench::AppState& s) {
        s.log.info("rendered " + std::to_string(report.frames) + " frames to " + out.string() + " (" +
                   std::to_string(report.render_ms_per_frame).substr(0, 5) + " ms render + " +
                   std::to_string(report.write_ms_per_frame).substr(0, 5) + " ms write per frame, " + report.encoder +
                   ")");
      };
    });
  }
  ImGui::EndDisabled();
  for (const auto& job : state.jobs.running())
    if (job.name == job_name) {
      ImGui::SameLine();
      ImGui::ProgressBar(static_cast<float>(job.progress), {200, 0});
      ImGui::SameLine();
      if (button("Cancel render")) state.jobs.cancel(job.id);
    }
  ImGui::TextDisabled("Same frames as `stewart render`; relative paths are relative to the folder the GUI started in.");
}

void drawPlotsSection(workbench::AppState& state, RenderPanelState& panel,
                      const std::shared_ptr<const Project>& project) {
  ImGui::SetNextItemWidth(-130);
  inputText("##plots folder", &panel.plots_folder);
  const std::size_t available = state.trajectory_runs.size() + (state.simulation ? 1 : 0);
  ImGui::BeginDisabled(available == 0 || state.jobs.isRunning("export plots"));
  if (button("Export plots")) {
    const fs::path folder = panel.plots_folder;
    // Copies: the job draws while the user goes on (and may rebuild the runs).
    auto runs = state.trajectory_runs;
    auto simulation = state.simulation;
    state.jobs.start("export plots", [project, runs = std::move(runs), simulation = std::move(simulation),
                                      folder](workbench::JobControl& control) {
      std::vector<Figure> figures;
      for (const auto& [name, run] : runs)
        for (auto& f : trajectoryFigures(project->model, run.built, run.analysis, name, fileStemForJob(name)))
          figures.push_back(std::move(f));
      if (simulation)
        for (auto& f : simulationFigures(project->model, simulation->result, "simulation " + simulation->trajectory,
                                         fileStemForJob("simulation_" + simulation->trajectory)))
          figures.push_back(std::move(f));
      fs::create_directories(folder);
      render::OffscreenRenderer renderer(1200, 600);  // its own OSMesa context, on this thread
      for (std::size_t i = 0; i < figures.size(); ++i) {
        render::writePng(renderer.renderChart(figures[i].chart), folder / figures[i].file);
        control.setProgress(static_cast<double>(i + 1) / figures.size());
      }
      const std::size_t count = figures.size();
      return workbench::JobFinish([count, folder](workbench::AppState& s) {
        s.log.info("exported " + std::to_string(count) + " plots to " + folder.string());
      });
    });
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::TextDisabled("%s", available == 0 ? "build a trajectory or run a simulation first"
                                           : (std::to_string(available) + " runs to draw").c_str());
}

}  // namespace

void drawRenderPanel(workbench::AppState& state, RenderPanelState& panel, const Camera* viewport_camera) {
  auto project = state.document.project();
  if (!project) {
    ImGui::TextDisabled("Open a project first.");
    return;
  }
  if (ImGui::CollapsingHeader("Video or frames", ImGuiTreeNodeFlags_DefaultOpen))
    drawVideoSection(state, panel, project, viewport_camera);
  if (ImGui::CollapsingHeader("Viewport image", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::SetNextItemWidth(-130);
    inputText("##PNG file", &panel.viewport_png);
    ImGui::SameLine();
    if (button("Save viewport")) panel.viewport_png_request = panel.viewport_png;
  }
  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) drawPlotsSection(state, panel, project);
}

}  // namespace stewart::panels
