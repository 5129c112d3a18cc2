#include "app/media/trajectory_video.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <system_error>

#include "app/render/image.hpp"
#include "app/render/offscreen_renderer.hpp"
#include "engine/core/error.hpp"
#include "engine/core/output_file.hpp"
#include "engine/core/resource_limits.hpp"

namespace stewart::media {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g s", t);
  return text;
}

// Index k with times[k] <= t < times[k + 1], clamped to [0, n - 2].
std::size_t segmentAt(const std::vector<double>& times, double t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t k = it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
  return std::min(k, times.size() - 2);
}

// a + s (b - a) for an angle, along the shorter way round.
double lerpAngle(double a, double b, double s) {
  double d = std::remainder(b - a, 2.0 * std::numbers::pi);
  return a + s * d;
}

std::filesystem::path framePath(const std::filesystem::path& folder, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", index);
  return folder / name;
}

}  // namespace

RenderTarget renderTargetOf(const std::filesystem::path& out) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".mp4") return RenderTarget::Mp4;
  if (ext == ".png") return RenderTarget::SinglePng;
  return RenderTarget::PngFrames;
}

void checkRenderOutput(const Project& project, const std::filesystem::path& out, const std::string& what) {
  if (renderTargetOf(out) != RenderTarget::PngFrames) {
    checkOutputPath(project, out, what);
    return;
  }
  if (isProjectInput(project, out))
    throw InputError(what + ": '" + out.string() + "' is an input of the project; choose another folder");
  checkOutputFolder(out, what);
}

std::vector<double> frameTimes(const PoseTrajectory& trajectory, const RenderSettings& settings, bool first_only) {
  if (trajectory.sampleCount() < 2)
    throw InputError(trajectory.origin + ": a render needs at least 2 samples, got " +
                     std::to_string(trajectory.sampleCount()));
  const double start = trajectory.times.front(), end = trajectory.times.back();
  const double from = settings.from.value_or(start), to = settings.to.value_or(end);
  if (settings.from && settings.to && !(to >= from))
    throw InputError("render window: --to " + seconds(to) + " is before --from " + seconds(from));
  if (from > end || to < start)
    throw InputError("render window " + seconds(from) + " .. " + seconds(to) + " lies outside the trajectory (" +
                     seconds(start) + " .. " + seconds(end) + ")");
  const double lo = std::max(from, start), hi = std::min(to, end);
  if (first_only) return {lo};
  std::vector<double> times;
  const double frames = std::floor((hi - lo) * settings.fps + 1e-9) + 1.0;
  requireWithinLimit(renderFrames(static_cast<double>(settings.width) * settings.height), frames, "render window",
                     seconds(hi - lo) + " at " + std::to_string(settings.fps) + " fps",
                     "; render a shorter window (--from, --to) or at a lower frame rate");
  const auto count = static_cast<long>(frames) - 1;
  for (long k = 0; k <= count; ++k) times.push_back(lo + static_cast<double>(k) / settings.fps);
  return times;
}

SceneState stateAt(const PoseTrajectory& trajectory, const ActuatorTrajectory* rates, double t, double trail) {
  const std::vector<double>& times = trajectory.times;
  const std::size_t k = segmentAt(times, t);
  const double s = std::clamp((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0);
  SceneState state;
  const Pose& a = trajectory.poses[k];
  const Pose& b = trajectory.poses[k + 1];
  for (int c = 0; c < 3; ++c) state.pose[c] = a[c] + s * (b[c] - a[c]);
  for (int c = 3; c < 6; ++c) state.pose[c] = lerpAngle(a[c], b[c], s);
  if (rates && rates->velocity.rows() == static_cast<Eigen::Index>(times.size())) {
    for (Eigen::Index i = 0; i < rates->velocity.cols(); ++i) {
      const double va = rates->velocity(static_cast<Eigen::Index>(k), i);
      const double vb = rates->velocity(static_cast<Eigen::Index>(k + 1), i);
      state.actuator_velocities.push_back(va + s * (vb - va));
    }
  }
  if (trail > 0.0) {
    const auto first = std::lower_bound(times.begin(), times.end(), t - trail) - times.begin();
    for (auto j = static_cast<std::size_t>(first); j <= k; ++j) state.path.push_back(trajectory.poses[j].head<3>());
    state.path.push_back(state.pose.head<3>());
  }
  return state;
}

RenderReport renderTrajectory(const Model& model, const BuiltTrajectory& built, const TrajectoryAnalysis& analysis,
                              const RenderSettings& settings, const std::filesystem::path& out,
                              const std::function<void(double)>& progress) {
  const auto started = Clock::now();
  RenderReport report;
  report.target = renderTargetOf(out);
  const std::vector<double> times = frameTimes(built.trajectory, settings, report.target == RenderTarget::SinglePng);
  report.start_s = times.front();
  report.end_s = times.back();

  std::optional<Mp4Writer> video;
  if (report.target == RenderTarget::Mp4) {
    VideoOptions options = settings.video;
    options.fps = settings.fps;
    video.emplace(out, settings.width, settings.height, options);  // checks sizes and the path first
    report.encoder = video->encoderName();
  } else {
    report.encoder = "png";
    if (report.target == RenderTarget::PngFrames) {
      std::error_code ec;
      std::filesystem::create_directories(out, ec);
      if (ec || !std::filesystem::is_directory(out))
        throw InputError(out.string() + ": cannot create the frames folder" + (ec ? ": " + ec.message() : ""));
    }
  }
  render::OffscreenRenderer renderer(settings.width, settings.height, settings.msaa);
  SceneOptions scene_options;
  scene_options.colouring = settings.colouring;
  scene_options.custom_camera = settings.camera;
  const ActuatorTrajectory* rates = &analysis.actuators;
  double render_ms = 0.0, write_ms = 0.0;
  for (std::size_t f = 0; f < times.size(); ++f) {
    auto t0 = Clock::now();
    SceneState state = stateAt(built.trajectory, rates, times[f], settings.trail);
    if (settings.overlay && settings.overlay->sampleCount() >= 2 && times[f] >= settings.overlay->times.front() &&
        times[f] <= settings.overlay->times.back())
      state.reference_pose = stateAt(*settings.overlay, nullptr, times[f], 0.0).pose;
    const render::Image frame = renderer.render(buildScene(model, state, scene_options));
    render_ms += msSince(t0);
    t0 = Clock::now();
    if (video) {
      video->addFrame(frame.rgba.data());
    } else {
      const auto path = report.target == RenderTarget::SinglePng ? out : framePath(out, static_cast<int>(f));
      render::writePng(frame, path);
      report.files.push_back(path);
    }
    write_ms += msSince(t0);
    if (progress) progress(static_cast<double>(f + 1) / static_cast<double>(times.size()));
  }
  if (video) {
    const auto t0 = Clock::now();
    video->finish();
    write_ms += msSince(t0);
    report.files.push_back(out);
  }
  report.frames = static_cast<int>(times.size());
  report.render_ms_per_frame = render_ms / report.frames;
  report.write_ms_per_frame = write_ms / report.frames;
  report.wall_s = msSince(started) / 1000.0;
  return report;
}

}  // namespace stewart::media
