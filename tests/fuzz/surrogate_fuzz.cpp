// Fuzz target of the surrogate reader (one respiratory signal per line):
// text -> parseSurrogateSignal in s and ms, and by chosen columns ->
// surrogateTrajectory, then the trajectory's checks.
//
//   build-fuzz/tests/fuzz_surrogate_reader -max_total_time=30 CORPUS_DIR

#include <sstream>
#include <string>

#include "engine/trajectory/surrogate.hpp"
#include "tests/fuzz/fuzz_targets.hpp"
#include "tests/fuzz/recording_checks.hpp"

namespace stewart::fuzz {

// The classic two-field layout in s and in ms, and a wide export read by its
// columns (value in cm in column 1, ms in column 3, one header row, commas).
void surrogateReader(Input data) {
  SurrogateOptions classic_s;
  classic_s.gain = 1e-3;
  SurrogateOptions classic_ms = classic_s;
  classic_ms.time_unit = "ms";
  SurrogateOptions chosen;
  chosen.time_unit = "ms";
  chosen.value_unit = "cm";
  chosen.columns = TraceColumns{3, {1}, 0, 1, TraceDelimiter::Comma};
  for (const SurrogateOptions& options : {classic_s, classic_ms, chosen}) {
    std::istringstream in{std::string(asText(data))};
    try {
      const SurrogateSignal signal = parseSurrogateSignal(in, "fuzz.txt", options.time_unit, options.columns);
      if (signal.times.size() != signal.values.size()) throw FuzzFinding("surrogate: times and values differ in count");
      checkTrajectory(surrogateTrajectory(signal, options, "fuzz.txt surrogate"), "surrogate");
    } catch (const InputError&) {
    }
  }
}

}  // namespace stewart::fuzz
