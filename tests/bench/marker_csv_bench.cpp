// Marker CSV import: the 1.6 MB chest recording of ../shared/data (30 markers,
// 2309 frames), read from disk and parsed per iteration. Target: under 50 ms.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/trajectory/marker_csv.hpp"

namespace {

using namespace stewart;

std::filesystem::path chestFile() {
  return std::filesystem::path(STEWART_SOURCE_DIR).parent_path() / "shared" / "data" / "chest" /
         "ChestVolume_sample_data.csv";
}

MarkerCsvOptions chestOptions() {
  MarkerCsvOptions options;
  options.rate_hz = 100.0;  // the file does not state its rate
  return options;
}

// File read plus parse, as a user's import does.
void BM_MarkerCsvChestImport(benchmark::State& state) {
  const auto path = chestFile();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/data/chest/ChestVolume_sample_data.csv is absent");
    return;
  }
  const auto options = chestOptions();
  for (auto _ : state) {
    MarkerRecording r = readMarkerCsv(path, options);
    benchmark::DoNotOptimize(r.positions.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(std::filesystem::file_size(path)));
}
BENCHMARK(BM_MarkerCsvChestImport)->Unit(benchmark::kMillisecond);

// Parse only, from a buffer already in memory.
void BM_MarkerCsvChestParse(benchmark::State& state) {
  const auto path = chestFile();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared/data/chest/ChestVolume_sample_data.csv is absent");
    return;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto options = chestOptions();
  for (auto _ : state) {
    MarkerRecording r = parseMarkerCsv(text, path.string(), options);
    benchmark::DoNotOptimize(r.positions.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_MarkerCsvChestParse)->Unit(benchmark::kMillisecond);

}  // namespace
