// Project trajectories end to end, as `stewart trajectory` runs them: the organ
// example's chest recording (import 1.6 MB CSV, markers -> poses, zero-phase
// low-pass, detrend, scale to fit by bisection on IK, joint plan at 1 kHz with
// FK per sample, limit check) and its generated breathing model.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "engine/project/project.hpp"
#include "engine/trajectory/trajectory_build.hpp"
#include "tests/bench/bench_support.hpp"

namespace {

using namespace stewart;

Project organProject() {
  return loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / "organ_breathing.json");
}

void buildAndCheck(benchmark::State& state, const std::string& trajectory) {
  bench::guarded(state, [&] {
    const Project project = organProject();
    const TrajectorySpec& spec = findTrajectory(project, trajectory);
    if (const auto missing = missingOptionalSource(spec)) {
      state.SkipWithError(missing->c_str());
      return;
    }
    int samples = 0;
    for (auto _ : state) {
      const BuiltTrajectory built = buildTrajectory(project.model, spec);
      const TrajectoryAnalysis analysis = analyzeTrajectory(project.model, built);
      samples = built.trajectory.sampleCount();
      benchmark::DoNotOptimize(analysis.summary.withinLimits());
    }
    state.counters["samples"] = samples;
  });
}

void BM_ChestRecordingPipeline(benchmark::State& state) {
  buildAndCheck(state, "chest_recording");
}
BENCHMARK(BM_ChestRecordingPipeline)->Unit(benchmark::kMillisecond);

void BM_BreathingModelPipeline(benchmark::State& state) {
  buildAndCheck(state, "breathing_model");
}
BENCHMARK(BM_BreathingModelPipeline)->Unit(benchmark::kMillisecond);

}  // namespace
