// Fuzz target of the surrogate reader (one respiratory signal per line):
// text -> parseSurrogateSignal in s and ms -> surrogateTrajectory, then the
// trajectory's checks.
//
//   build-fuzz/tests/fuzz_surrogate_reader -max_total_time=30 CORPUS_DIR

#include <sstream>
#include <string>

#include "engine/trajectory/surrogate.hpp"
#include "tests/fuzz/fuzz_targets.hpp"
#include "tests/fuzz/recording_checks.hpp"

namespace stewart::fuzz {

void surrogateReader(Input data) {
  for (const char* time_unit : {"s", "ms"}) {
    std::istringstream in{std::string(asText(data))};
    try {
      SurrogateOptions options;
      options.time_unit = time_unit;
      options.gain = 1e-3;
      const SurrogateSignal signal = parseSurrogateSignal(in, "fuzz.txt", time_unit);
      if (signal.times.size() != signal.values.size()) throw FuzzFinding("surrogate: times and values differ in count");
      checkTrajectory(surrogateTrajectory(signal, options, "fuzz.txt surrogate"), "surrogate");
    } catch (const InputError&) {
    }
  }
}

}  // namespace stewart::fuzz
