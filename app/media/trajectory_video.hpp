#pragma once
// A trajectory as a motion video or PNG frames: frames at a fixed rate over a
// time window, each the scene of the model at the interpolated pose (with
// limit colours and the point-of-interest trail), rendered offscreen and
// written as H.264 MP4, one PNG, or a folder of numbered PNGs. The CLI's
// `render` command and the `render` job kind both run this.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/video/mp4_writer.hpp"
#include "engine/project/project.hpp"
#include "engine/scene/scene_builder.hpp"
#include "engine/trajectory/trajectory_build.hpp"

namespace stewart::media {

// What `out` names: "x.mp4" a video, "x.png" one frame, anything else a folder
// of frames frame_00000.png, frame_00001.png, ...
enum class RenderTarget { Mp4, SinglePng, PngFrames };
RenderTarget renderTargetOf(const std::filesystem::path& out);

// The check of a render output before anything is rendered: a video or a
// single frame as every output file (checkOutputPath: never a project input,
// never over a folder, device, FIFO or socket); a frames folder must not
// exist as anything but a folder. `what` names the option or job.
void checkRenderOutput(const Project& project, const std::filesystem::path& out, const std::string& what);

struct RenderSettings {
  int width = 1280, height = 720;  // pixels (even for MP4)
  int fps = 30;
  int msaa = 4;
  Camera camera;                   // resolved by the caller (preset or project camera)
  std::optional<double> from, to;  // s; default: the trajectory's start and end
  LimitColouring colouring = LimitColouring::Worst;
  double trail = 2.0;  // s of point-of-interest path shown behind the platform
  VideoOptions video;  // preset and crf; its fps is taken from `fps`
  // A second motion drawn as a ghost over the first (SceneState::reference_pose),
  // e.g. the commanded trajectory over a simulated one; only where it has samples.
  const PoseTrajectory* overlay = nullptr;
};

struct RenderReport {
  RenderTarget target = RenderTarget::Mp4;
  int frames = 0;
  double start_s = 0.0, end_s = 0.0;  // time window rendered
  double wall_s = 0.0;                // everything, set-up included
  double render_ms_per_frame = 0.0;   // scene + draw + read-back
  double write_ms_per_frame = 0.0;    // encode or PNG write
  std::string encoder;                // "libx264", or "png"
  std::vector<std::filesystem::path> files;
};

// Frame times from + k / fps while <= to, with from/to defaulting to the
// trajectory's start and end; only the first with `first_only` (a single PNG).
// InputError if the window is empty or outside the trajectory, naming the
// times, or if it holds more frames than renderFrames() accepts
// (engine/core/resource_limits.hpp), with what they would cost.
std::vector<double> frameTimes(const PoseTrajectory& trajectory, const RenderSettings& settings,
                               bool first_only = false);

// Scene state at time t: pose interpolated linearly between the samples
// around t (angles along the shorter way), actuator velocities likewise from
// `rates` (if given), and the platform origin's path over [t - trail, t].
SceneState stateAt(const PoseTrajectory& trajectory, const ActuatorTrajectory* rates, double t, double trail);

// Renders and writes. progress(fraction) is called after every frame.
RenderReport renderTrajectory(const Model& model, const BuiltTrajectory& built, const TrajectoryAnalysis& analysis,
                              const RenderSettings& settings, const std::filesystem::path& out,
                              const std::function<void(double)>& progress = {});

}  // namespace stewart::media
