// `stewart render PROJECT [--source NAME] --out FILE.mp4|FILE.png|DIR`: renders
// one of the project's trajectories offscreen (no display needed) to an H.264
// MP4, a single PNG frame, or a folder of numbered PNG frames.

#include <fmt/format.h>

#include <memory>
#include <system_error>

#include "app/cli/cli_common.hpp"
#include "app/media/trajectory_video.hpp"
#include "engine/core/error.hpp"

namespace stewart::cli {
namespace {

struct RenderOptions {
  std::string project;
  std::string source;
  std::string overlay;
  std::string out;
  std::string size = "1280x720";
  int fps = 30;
  std::string camera = "isometric";
  std::optional<double> from, to;
  std::string colouring = "worst";
  double trail = 2.0;
  int msaa = 4;
  std::string preset = "veryfast";
  int crf = 20;
  std::vector<std::string> overrides;
};

const TrajectorySpec& chooseTrajectory(const Project& project, const std::string& name) {
  if (!name.empty()) return findTrajectory(project, name);
  if (project.trajectories.empty())
    throw InputError(fmt::format("{}: the project has no trajectories to render", project.path.string()));
  return project.trajectories.front();  // the rule: no source named = the first trajectory
}

const char* targetName(media::RenderTarget target) {
  switch (target) {
    case media::RenderTarget::Mp4:
      return "H.264 MP4";
    case media::RenderTarget::SinglePng:
      return "PNG frame";
    case media::RenderTarget::PngFrames:
      return "PNG frames";
  }
  return "";
}

int runRender(const RenderOptions& o) {
  const Project project = loadProjectChecked(o.project, o.overrides);
  const TrajectorySpec& spec = chooseTrajectory(project, o.source);
  const auto [width, height] = parseFrameSize(o.size, "--size", o.msaa);
  media::RenderSettings settings;
  settings.width = width;
  settings.height = height;
  settings.fps = o.fps;
  settings.msaa = o.msaa;
  settings.camera = findCamera(project, o.camera);
  settings.from = o.from;
  settings.to = o.to;
  settings.colouring = parseLimitColouring(o.colouring);
  settings.trail = o.trail;
  settings.video.preset = o.preset;
  settings.video.crf = o.crf;
  media::checkRenderOutput(project, o.out, "--out");
  if (const auto missing = missingOptionalSource(spec))
    throw InputError(fmt::format("trajectory '{}': {}", spec.name, *missing));
  const BuiltTrajectory built = buildTrajectory(project.model, spec);
  const TrajectoryAnalysis analysis = analyzeTrajectory(project.model, built);
  std::optional<BuiltTrajectory> overlay;
  if (!o.overlay.empty()) {
    const TrajectorySpec& other = findTrajectory(project, o.overlay);
    if (const auto missing = missingOptionalSource(other))
      throw InputError(fmt::format("--overlay: trajectory '{}': {}", other.name, *missing));
    overlay = buildTrajectory(project.model, other);
    settings.overlay = &overlay->trajectory;
  }
  ProgressLine line(fmt::format("render '{}'", spec.name));
  const media::RenderReport report =
      media::renderTrajectory(project.model, built, analysis, settings, o.out, [&](double f) { line.update(f); });
  line.finish();
  fmt::print("rendered trajectory '{}' of '{}': {} frame{} {}x{} at {} fps, t = {:.6g} .. {:.6g} s, camera {}\n",
             spec.name, project.name, report.frames, report.frames == 1 ? "" : "s", width, height, o.fps,
             report.start_s, report.end_s, settings.camera.name);
  if (overlay) fmt::print("  overlay  trajectory '{}' as a translucent ghost\n", o.overlay);
  fmt::print("  wrote    {} ({}{})\n", o.out, targetName(report.target),
             report.target == media::RenderTarget::Mp4 ? ", " + report.encoder + " preset " + o.preset : "");
  fmt::print("  time     {:.2f} s: {:.1f} ms/frame rendering, {:.1f} ms/frame {}\n", report.wall_s,
             report.render_ms_per_frame, report.write_ms_per_frame,
             report.target == media::RenderTarget::Mp4 ? "encoding" : "writing PNG");
  if (!analysis.summary.withinLimits())
    fmt::print("  limits   VIOLATED: {} (see `stewart trajectory`)\n", analysis.violations.empty()
                                                                           ? std::string("samples out of limits")
                                                                           : analysis.violations.front().describe());
  return kExitOk;
}

}  // namespace

Command addRenderCommand(CLI::App& root) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* app = root.add_subcommand(
      "render", "Render a project trajectory offscreen to an MP4 video, one PNG frame or a folder of PNG frames");
  app->add_option("project", o->project, "Project file (.json)")->required()->type_name("PROJECT");
  app->add_option("--source", o->source, "Trajectory to render (default: the project's first)")->type_name("NAME");
  app->add_option("--overlay", o->overlay,
                  "Another trajectory of the project drawn as a translucent ghost over the first, to compare them")
      ->type_name("NAME");
  app->add_option("--out", o->out,
                  "FILE.mp4 (H.264 video), FILE.png (one frame at --from) or DIR (frame_00000.png, ...)")
      ->required()
      ->type_name("PATH");
  app->add_option("--size", o->size, "Frame size in pixels (even for MP4)")->type_name("WxH")->capture_default_str();
  app->add_option("--fps", o->fps, "Frames per second")->check(wholeIn(1, 240))->capture_default_str();
  app->add_option("--camera", o->camera, "front, side, top, isometric, or a camera of the project's \"cameras\"")
      ->capture_default_str();
  app->add_option("--from", o->from, "Start of the time window [s] (default: the trajectory's start)")
      ->check(realIn(-1e9, 1e9, "s"))
      ->type_name("T");
  app->add_option("--to", o->to, "End of the time window [s] (default: the trajectory's end)")
      ->check(realIn(-1e9, 1e9, "s"))
      ->type_name("T");
  app->add_option("--colouring", o->colouring,
                  "Leg colours by remaining margin: position (stroke/angle), velocity, worst (of both), none")
      ->check(CLI::IsMember({"position", "velocity", "worst", "none"}))
      ->capture_default_str();
  app->add_option("--trail", o->trail, "Seconds of point-of-interest path drawn behind the platform")
      ->check(realIn(0.0, 1e6, "s"))
      ->capture_default_str();
  app->add_option("--msaa", o->msaa, "Antialiasing samples (1 = off)")->check(wholeIn(1, 16))->capture_default_str();
  app->add_option("--preset", o->preset, "x264 speed preset: ultrafast .. veryslow (MP4 only)")->capture_default_str();
  app->add_option("--crf", o->crf, "x264 quality, 0 (lossless) .. 51 (MP4 only)")
      ->check(wholeIn(0, 51))
      ->capture_default_str();
  addOverrideOption(*app, o->overrides);
  app->footer(
      "Renders offscreen through OSMesa (llvmpipe): no display or GPU needed. Exit codes: 0 written, 1 no offscreen "
      "GL context could be made, 2 bad input (unknown trajectory or camera, bad size, malformed source file, "
      "unwritable output).");
  return {app, [o] { return runRender(*o); }};
}

}  // namespace stewart::cli
