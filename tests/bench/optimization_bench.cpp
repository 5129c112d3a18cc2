// Worst-case optimisation on the DLR 8-DOF project at the paper's size
// (N = 30 control points for each of the eight motors, both axis set-ups of
// paper 000), one start and one sign per iteration. Issue 6's target: under
// 10 s on one core. Counters: Ipopt iterations, objective evaluations, the
// peak torque found and the static estimate alpha I + M_L.

#include <benchmark/benchmark.h>

#include <filesystem>

#include "engine/optimization/worst_case.hpp"
#include "engine/project/project.hpp"
#include "tests/bench/bench_support.hpp"

namespace {

using namespace stewart;

void worstCaseOneStart(benchmark::State& state, int axis, double t_end) {
  bench::guarded(state, [&] {
    const Project project = loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / "dlr_8dof.json");
    WorstCaseObjective objective;
    objective.axis = axis;
    WorstCaseOptions options;
    options.control_points = 30;
    options.t_end = t_end;
    options.signs = {1};
    WorstCaseResult result;
    for (auto _ : state) {
      result = solveWorstCase(project.model, objective, options);
      benchmark::DoNotOptimize(result.runs.data());
    }
    const WorstCaseRun& run = result.runs.front();
    if (!run.ok()) {
      state.SkipWithError(result.message.c_str());
      return;
    }
    state.counters["iterations"] = run.solve.iterations;
    state.counters["objective_evaluations"] = run.solve.objective_evaluations;
    state.counters["peak_N_m"] = run.peak_value;
    state.counters["static_N_m"] = result.static_estimate.value;
    state.counters["refinements"] = run.refinements;
  });
}

void BM_WorstCaseAxis7OneStart(benchmark::State& state) {
  worstCaseOneStart(state, 0, 5.0);
}
void BM_WorstCaseAxis8OneStart(benchmark::State& state) {
  worstCaseOneStart(state, 1, 3.0);
}

BENCHMARK(BM_WorstCaseAxis7OneStart)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_WorstCaseAxis8OneStart)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
