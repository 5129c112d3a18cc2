#include "app/media/render_job.hpp"

#include <cstdio>
#include <system_error>

#include "app/media/trajectory_video.hpp"
#include "engine/core/error.hpp"

namespace stewart::media {

void runRenderJob(const Project& project, const JobSpec& job, const std::filesystem::path& out_dir,
                  const ProgressFn& progress, JobOutcome& outcome) {
  const auto& spec = std::get<RenderJobSpec>(job.spec);
  const TrajectorySpec& trajectory = findTrajectory(project, spec.trajectory);
  if (const auto missing = missingOptionalSource(trajectory)) {
    outcome.status = "skipped";
    outcome.message = "trajectory '" + trajectory.name + "': " + *missing;
    return;
  }
  const std::filesystem::path out = out_dir / spec.file;
  checkRenderOutput(project, out, "job '" + job.name + "'");
  const BuiltTrajectory built = buildTrajectory(project.model, trajectory);
  const TrajectoryAnalysis analysis = analyzeTrajectory(project.model, built);
  RenderSettings settings;
  settings.width = spec.width;
  settings.height = spec.height;
  settings.msaa = kRenderJobMsaa;
  settings.fps = spec.fps;
  settings.camera = findCamera(project, spec.camera);
  settings.from = spec.from;
  settings.to = spec.to;
  settings.colouring = parseLimitColouring(spec.colouring);
  settings.trail = spec.trail;
  settings.video.preset = "veryfast";
  const RenderReport report = renderTrajectory(project.model, built, analysis, settings, out, [&](double f) {
    if (progress) progress(job.name, f);
  });
  outcome.files.push_back(spec.file);
  auto put = [&](const std::string& key, const nlohmann::json& value, const std::string& unit) {
    outcome.metrics[key] = value;
    if (!unit.empty()) outcome.units[key] = unit;
  };
  put("frames", report.frames, "");
  put("width_px", spec.width, "px");
  put("height_px", spec.height, "px");
  put("fps", spec.fps, "1/s");
  put("start_s", report.start_s, "s");
  put("end_s", report.end_s, "s");
  put("render_ms_per_frame", report.render_ms_per_frame, "ms");
  put("write_ms_per_frame", report.write_ms_per_frame, "ms");
  put("within_limits", analysis.summary.withinLimits(), "");
  char message[256];
  std::snprintf(message, sizeof message,
                "%d frames %dx%d at %d fps (%.3g..%.3g s) to %s, %.1f ms/frame render, %.1f write", report.frames,
                spec.width, spec.height, spec.fps, report.start_s, report.end_s, spec.file.c_str(),
                report.render_ms_per_frame, report.write_ms_per_frame);
  outcome.message = message;
}

void registerRenderJobRunner() {
  registerJobRunner("render", runRenderJob);
}

}  // namespace stewart::media
