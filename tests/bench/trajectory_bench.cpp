// Joint-space planning benchmarks on the organ-motion platform (paper 001,
// projects/organ_breathing.json): fit the cubic plan to 480 knots at 0.25 s for
// the six cranks, sample it at 1 kHz over 120 s and limit-check the samples.
// Target: fit + sampling + limit check of the 120,000 samples under 20 ms.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "engine/project/project.hpp"
#include "engine/trajectory/cubic_planner.hpp"
#include "engine/trajectory/trajectory_limits.hpp"
#include "tests/bench/bench_support.hpp"

namespace {

using namespace stewart;

constexpr int kKnots = 480;
constexpr double kKnotStep = 0.25;    // s
constexpr int kSamples = 120000;      // 1 kHz over 120 s
constexpr double kSampleStep = 1e-3;  // s

const Model& organModel() {
  static const Model model =
      loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / "organ_breathing.json").model;
  return model;
}

struct Knots {
  std::vector<double> times;
  Eigen::MatrixXd angles;
};

// Breathing-like crank angles around the home angle: ~0.25 Hz, a phase per joint.
const Knots& breathingKnots() {
  static const Knots knots = [] {
    Knots k;
    k.times.resize(kKnots);
    k.angles.resize(kKnots, 6);
    for (int j = 0; j < kKnots; ++j) {
      const double t = kKnotStep * j;
      k.times[j] = t;
      for (int i = 0; i < 6; ++i)
        k.angles(j, i) = 0.5236 + 0.08 * std::sin(2 * std::numbers::pi * 0.25 * t + i) + 0.02 * std::sin(0.7 * t);
    }
    return k;
  }();
  return knots;
}

const std::vector<double>& sampleTimes() {
  static const std::vector<double> times = [] {
    std::vector<double> t(kSamples);
    for (int k = 0; k < kSamples; ++k) t[k] = kSampleStep * k;
    return t;
  }();
  return times;
}

using bench::guarded;

// (1) The clamped cubic spline through 480 knots for 6 joints.
void BM_PlanFit480x6(benchmark::State& state) {
  const Knots& k = breathingKnots();
  for (auto _ : state) {
    CubicJointPlan plan = CubicJointPlan::fit(k.times, k.angles);
    benchmark::DoNotOptimize(&plan);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kKnots * 6);
}
BENCHMARK(BM_PlanFit480x6)->Unit(benchmark::kMicrosecond);

// (2) Sampling the plan at 1 kHz over 120 s (positions, velocities, accelerations).
void BM_PlanSample1kHz120s(benchmark::State& state) {
  const Knots& k = breathingKnots();
  const CubicJointPlan plan = CubicJointPlan::fit(k.times, k.angles);
  Eigen::MatrixXd q, qd, qdd;
  for (auto _ : state) {
    plan.sample(sampleTimes(), q, qd, qdd);
    benchmark::DoNotOptimize(q.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kSamples);
}
BENCHMARK(BM_PlanSample1kHz120s)->Unit(benchmark::kMillisecond);

// (3) Limit check of the 120,000 samples.
void BM_PlanLimitCheck120k(benchmark::State& state) {
  guarded(state, [&] {
    const Model& model = organModel();
    const Knots& k = breathingKnots();
    Eigen::MatrixXd q, qd, qdd;
    CubicJointPlan::fit(k.times, k.angles).sample(sampleTimes(), q, qd, qdd);
    std::size_t reports = 0;
    for (auto _ : state) {
      LimitSummary summary;
      const auto v = checkActuatorLimits(model, sampleTimes(), q, qd, qdd, 8, &summary);
      reports = v.size();
      benchmark::DoNotOptimize(summary.actuators.data());
    }
    state.counters["violations"] = static_cast<double>(reports);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kSamples);
  });
}
BENCHMARK(BM_PlanLimitCheck120k)->Unit(benchmark::kMillisecond);

// (4) The whole pipeline: fit, sample, check (the 20 ms target).
void BM_PlanFitSampleCheck(benchmark::State& state) {
  guarded(state, [&] {
    const Model& model = organModel();
    const Knots& k = breathingKnots();
    Eigen::MatrixXd q, qd, qdd;
    for (auto _ : state) {
      const CubicJointPlan plan = CubicJointPlan::fit(k.times, k.angles);
      plan.sample(sampleTimes(), q, qd, qdd);
      LimitSummary summary;
      const auto v = checkActuatorLimits(model, sampleTimes(), q, qd, qdd, 8, &summary);
      benchmark::DoNotOptimize(v.data());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kSamples);
  });
}
BENCHMARK(BM_PlanFitSampleCheck)->Unit(benchmark::kMillisecond);

}  // namespace
