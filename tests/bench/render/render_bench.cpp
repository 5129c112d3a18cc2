// Rendering speed: one 1280x720 frame of the 8-DOF scene (scene building,
// drawing with 4x MSAA or without, read-back), the same plus H.264 encoding (the per-frame
// cost of a video), and one 1200x600 chart. Targets (issue 4): a frame in at
// most 25 ms with two llvmpipe threads; 3600 frames rendered and encoded in
// under 3 minutes, i.e. under 50 ms per frame.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "app/media/trajectory_video.hpp"
#include "app/render/chart_renderer.hpp"
#include "app/render/offscreen_renderer.hpp"
#include "app/video/mp4_writer.hpp"
#include "engine/plot/trajectory_charts.hpp"
#include "engine/project/project.hpp"
#include "tests/bench/bench_support.hpp"

namespace {

using namespace stewart;

Project dlrProject() {
  return loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / "dlr_8dof.json");
}

// The platform heaving and rolling, so every frame differs.
SceneState movingState(const Model& m, int frame) {
  const double t = frame / 30.0;
  SceneState s;
  s.pose = m.home;
  s.pose[kZ] += 0.15 * std::sin(2 * M_PI * 0.5 * t);
  s.pose[kRoll] += 0.05 * std::sin(2 * M_PI * 0.3 * t);
  s.axis_angles = {0.5 * t, 0.1};
  return s;
}

// One frame before the timed ones: llvmpipe compiles its shaders on the first
// draw (about 100 ms), which a short run (CI's --benchmark_min_time=0.01, one
// iteration) would otherwise report as the time per frame.
void warmUp(render::OffscreenRenderer& renderer, const Model& model, const SceneOptions& options) {
  for (int frame = 0; frame < 3; ++frame)
    benchmark::DoNotOptimize(renderer.render(buildScene(model, movingState(model, frame), options)).rgba.data());
}

// msaa_samples: 4 for the still picture and videos, 1 for the frames of a
// playing motion in the GUI.
void renderFrames(benchmark::State& state, int msaa_samples) {
  bench::guarded(state, [&] {
    const Project p = dlrProject();
    render::OffscreenRenderer renderer(1280, 720, msaa_samples);
    SceneOptions options;
    options.custom_camera = findCamera(p, "isometric");
    warmUp(renderer, p.model, options);
    int frame = 0;
    for (auto _ : state) {
      const render::Image image = renderer.render(buildScene(p.model, movingState(p.model, frame++), options));
      benchmark::DoNotOptimize(image.rgba.data());
    }
    state.counters["shapes"] = static_cast<double>(buildScene(p.model, movingState(p.model, 0), options).shapes.size());
  });
}

void BM_Render8DofFrame1280x720(benchmark::State& state) {
  renderFrames(state, 4);
}
// The README's target, which CI checks (scripts/check_bench_targets.py): half
// a second of frames even in CI's short smoke run, whose single frame would
// be mostly llvmpipe waking its threads, and the CPU time of every thread
// beside the wall time, so a busy machine is not taken for a slow renderer.
BENCHMARK(BM_Render8DofFrame1280x720)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_Render8DofFrame1280x720NoMsaa(benchmark::State& state) {
  renderFrames(state, 1);
}
BENCHMARK(BM_Render8DofFrame1280x720NoMsaa)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderAndEncodeFrame1280x720(benchmark::State& state) {
  bench::guarded(state, [&] {
    const Project p = dlrProject();
    render::OffscreenRenderer renderer(1280, 720);
    SceneOptions options;
    options.custom_camera = findCamera(p, "isometric");
    const auto path = std::filesystem::path(STEWART_TEST_OUTPUT_DIR) / "bench_render.mp4";
    std::filesystem::create_directories(path.parent_path());
    VideoOptions video;
    video.preset = "veryfast";  // what `stewart render` and render jobs use
    Mp4Writer writer(path, 1280, 720, video);
    warmUp(renderer, p.model, options);
    int frame = 0;
    for (auto _ : state) {
      const render::Image image = renderer.render(buildScene(p.model, movingState(p.model, frame++), options));
      writer.addFrame(image.rgba.data());
    }
    writer.finish();
    state.counters["frames_in_3_min"] =
        benchmark::Counter(static_cast<double>(frame) * 180.0, benchmark::Counter::kIsRate);
  });
}
BENCHMARK(BM_RenderAndEncodeFrame1280x720)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ChartPng1200x600(benchmark::State& state) {
  bench::guarded(state, [&] {
    const Project p = dlrProject();
    const TrajectorySpec& spec = findTrajectory(p, "roll_chirp");
    const BuiltTrajectory built = buildTrajectory(p.model, spec);
    const auto figures = trajectoryFigures(p.model, built, analyzeTrajectory(p.model, built), spec.name, "bench");
    const auto path = std::filesystem::path(STEWART_TEST_OUTPUT_DIR) / "bench_chart.png";
    for (auto _ : state) render::writeChartPng(figures[1].chart, path);
  });
}
BENCHMARK(BM_ChartPng1200x600)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
