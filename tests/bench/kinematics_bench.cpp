// Kinematics benchmarks on the 8-DOF simulator's hexapod (projects/dlr_8dof.json).
// These are the figures the README reports; run them with scripts/bench.sh.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/workspace.hpp"
#include "engine/project/project.hpp"
#include "tests/bench/bench_support.hpp"

namespace {

using namespace stewart;

constexpr std::size_t kPoseCount = 4096;

const Model& hexapodModel() {
  static const Model model =
      loadProject(std::filesystem::path(STEWART_SOURCE_DIR) / "projects" / "dlr_8dof.json").model;
  return model;
}

// Poses near home: +-2 cm in position, +-3 deg in orientation, fixed seed.
const std::vector<Pose>& posesNearHome() {
  static const std::vector<Pose> poses = [] {
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> position(-0.02, 0.02);
    std::uniform_real_distribution<double> angle(-3.0 * std::numbers::pi / 180.0, 3.0 * std::numbers::pi / 180.0);
    const Pose home = hexapodModel().home;
    std::vector<Pose> out(kPoseCount);
    for (Pose& p : out) {
      p = home + makePose(position(rng), position(rng), position(rng), angle(rng), angle(rng), angle(rng));
    }
    return out;
  }();
  return poses;
}

using bench::guarded;

// (1) 6-UPS IK, one pose per call.
void BM_HexapodIkPerCall(benchmark::State& state) {
  guarded(state, [&] {
    const HexapodGeometry geometry = hexapodGeometry(hexapodModel());
    const std::vector<Pose>& poses = posesNearHome();
    std::size_t k = 0;
    for (auto _ : state) {
      Vec6 lengths = legLengths(geometry, poses[k]);
      benchmark::DoNotOptimize(lengths);
      k = (k + 1) & (kPoseCount - 1);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  });
}
BENCHMARK(BM_HexapodIkPerCall);

// (2) 6-UPS IK over 4096 poses per iteration.
void BM_HexapodIkBatch(benchmark::State& state) {
  guarded(state, [&] {
    const HexapodGeometry geometry = hexapodGeometry(hexapodModel());
    const std::vector<Pose>& poses = posesNearHome();
    std::vector<Vec6> lengths(kPoseCount);
    for (auto _ : state) {
      legLengthsBatch(geometry, poses, lengths);
      benchmark::DoNotOptimize(lengths.data());
      benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoseCount));
  });
}
BENCHMARK(BM_HexapodIkBatch);

// (2b) 6-UPS IK over 4096 poses held as columns (structure of arrays).
void BM_HexapodIkColumns(benchmark::State& state) {
  guarded(state, [&] {
    const HexapodGeometry geometry = hexapodGeometry(hexapodModel());
    const std::vector<Pose>& poses = posesNearHome();
    std::vector<double> in[6], out[6];
    for (int c = 0; c < 6; ++c) {
      in[c].resize(kPoseCount);
      out[c].resize(kPoseCount);
      for (std::size_t k = 0; k < kPoseCount; ++k) in[c][k] = poses[k][c];
    }
    const PoseColumns columns{in[0].data(), in[1].data(), in[2].data(), in[3].data(),
                              in[4].data(), in[5].data(), kPoseCount};
    const LegLengthColumns lengths{
        {out[0].data(), out[1].data(), out[2].data(), out[3].data(), out[4].data(), out[5].data()}};
    for (auto _ : state) {
      legLengthsColumns(geometry, columns, lengths);
      benchmark::DoNotOptimize(out[5].data());
      benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoseCount));
  });
}
BENCHMARK(BM_HexapodIkColumns);

// (3) General IK with the full limit report (strokes, joint cones, serial axes).
void BM_InverseKinematicsWithLimits(benchmark::State& state) {
  guarded(state, [&] {
    const Model& model = hexapodModel();
    const std::vector<Pose>& poses = posesNearHome();
    std::size_t k = 0;
    for (auto _ : state) {
      IkResult result = inverseKinematics(model, poses[k]);
      benchmark::DoNotOptimize(result);
      k = (k + 1) & (kPoseCount - 1);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  });
}
BENCHMARK(BM_InverseKinematicsWithLimits);

// (4) FK by Newton along a smooth trajectory sampled at 1 kHz, each solve
// starting from the previous solution (what a real-time loop does).
void BM_ForwardKinematicsTracking(benchmark::State& state) {
  guarded(state, [&] {
    const Model& model = hexapodModel();
    constexpr double kRate = 1000.0;  // Hz
    std::vector<Pose> path(kPoseCount);
    std::vector<VecN> lengths(kPoseCount);
    for (std::size_t k = 0; k < kPoseCount; ++k) {
      const double t = static_cast<double>(k) / kRate;
      const double w = 2.0 * std::numbers::pi * 0.25;  // a 4 s period: slow motion
      path[k] = model.home + makePose(0.05 * std::sin(w * t), 0.04 * std::sin(1.3 * w * t + 0.4),
                                      0.03 * std::sin(0.7 * w * t + 1.0), 0.05 * std::sin(1.1 * w * t + 0.2),
                                      0.04 * std::sin(0.9 * w * t + 0.7), 0.06 * std::sin(1.7 * w * t + 1.3));
      if (!actuatorCoordinates(model, path[k], lengths[k])) throw std::runtime_error("trajectory leaves the reach");
    }
    std::size_t k = 0;
    Pose previous = path[0];
    std::int64_t iterations = 0;
    std::int64_t failures = 0;
    for (auto _ : state) {
      const FkResult result = forwardKinematics(model, lengths[k], previous);
      benchmark::DoNotOptimize(result.pose);
      iterations += result.iterations;
      if (result.status != FkStatus::Converged) ++failures;
      previous = result.pose;
      if (++k == kPoseCount) {  // the path does not close: restart from its first pose
        k = 0;
        previous = path[0];
      }
    }
    state.counters["iters"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
    state.counters["failures"] = static_cast<double>(failures);
  });
}
BENCHMARK(BM_ForwardKinematicsTracking);

// (5) Every assembly mode of a general (irregular) 6-6 platform: the hexapod's
// joints moved by up to 3 cm each, so no symmetry helps the search.
void BM_AllAssemblyModesGeneral66(benchmark::State& state) {
  guarded(state, [&] {
    Model model = hexapodModel();
    model.serial_axes.clear();
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> offset(-0.03, 0.03);
    for (Leg& leg : model.legs) {
      leg.base += Vec3(offset(rng), offset(rng), offset(rng));
      leg.platform += Vec3(offset(rng), offset(rng), offset(rng));
    }
    VecN lengths;
    if (!actuatorCoordinates(model, model.home, lengths)) throw std::runtime_error("home pose does not close");
    std::size_t modes = 0;
    for (auto _ : state) {
      const std::vector<AssemblyMode> found = allAssemblyModes(model, lengths);
      modes = found.size();
      benchmark::DoNotOptimize(found.data());
    }
    state.counters["modes"] = static_cast<double>(modes);
  });
}
BENCHMARK(BM_AllAssemblyModesGeneral66)->Unit(benchmark::kMillisecond);

// The example's mechanism alone, its motion limits set aside.
const Model& mechanismModel() {
  static const Model model = [] {
    Model m = hexapodModel();
    m.motion_limits = MotionLimits{};
    return m;
  }();
  return model;
}

// (6) Reachable positions at zero orientation on a 100 x 100 x 100 grid that
// encloses the workspace, of `model`.
void positionWorkspace100Cubed(benchmark::State& state, const Model& model) {
  guarded(state, [&] {
    const Vec3 rpy = Vec3::Zero();
    const WorkspaceGrid grid = automaticPositionGrid(model, rpy, 100);
    std::int64_t reachable = 0;
    for (auto _ : state) {
      const WorkspaceResult result = positionWorkspace(model, rpy, grid);
      reachable = result.reachable_count;
      benchmark::DoNotOptimize(result.reachable.data());
    }
    state.counters["reachable"] = static_cast<double>(reachable);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * grid.counts[0] * grid.counts[1] *
                            grid.counts[2]);
  });
}
// The mechanism's limits alone.
void BM_PositionWorkspace100Cubed(benchmark::State& state) {
  positionWorkspace100Cubed(state, mechanismModel());
}
BENCHMARK(BM_PositionWorkspace100Cubed)->Unit(benchmark::kMillisecond);

// With the example's motion limits: the pose range and, at every point
// within the other limits, the Jacobian's condition number.
void BM_PositionWorkspace100CubedMotionLimits(benchmark::State& state) {
  positionWorkspace100Cubed(state, hexapodModel());
}
BENCHMARK(BM_PositionWorkspace100CubedMotionLimits)->Unit(benchmark::kMillisecond);

}  // namespace
