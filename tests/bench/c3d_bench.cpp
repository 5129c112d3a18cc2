// C3D reader benchmarks on the Qualisys sample from ../shared/data (55 points,
// 340 float frames, 69 analog channels at 10 samples a frame, 1.25 MB).

#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "engine/trajectory/c3d.hpp"

namespace {

std::filesystem::path qualisysPath() {
  return std::filesystem::path(STEWART_SOURCE_DIR).parent_path() / "shared" / "data" / "c3d" / "ezc3d_Qualisys.c3d";
}

// Whole read, file system included.
void BM_C3dReadQualisys(benchmark::State& state) {
  if (!std::filesystem::exists(qualisysPath())) {
    state.SkipWithError("../shared/data/c3d/ezc3d_Qualisys.c3d is absent");
    return;
  }
  for (auto _ : state) {
    const stewart::C3dFile c3d = stewart::readC3d(qualisysPath());
    benchmark::DoNotOptimize(c3d.markers.positions.data());
  }
}
BENCHMARK(BM_C3dReadQualisys)->Unit(benchmark::kMillisecond);

// Parsing bytes already in memory.
void BM_C3dParseQualisys(benchmark::State& state) {
  std::ifstream in(qualisysPath(), std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) {
    state.SkipWithError("../shared/data/c3d/ezc3d_Qualisys.c3d is absent");
    return;
  }
  for (auto _ : state) {
    const stewart::C3dFile c3d = stewart::parseC3d(bytes, "Qualisys.c3d");
    benchmark::DoNotOptimize(c3d.markers.positions.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(bytes.size()));
}
BENCHMARK(BM_C3dParseQualisys)->Unit(benchmark::kMillisecond);

}  // namespace
