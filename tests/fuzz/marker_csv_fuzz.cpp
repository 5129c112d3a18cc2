// Fuzz target of the marker CSV reader (plain and Vicon Nexus layouts):
// text -> parseMarkerCsv with the rate taken from the file and at 100 Hz,
// then the recording's checks.
//
//   build-fuzz/tests/fuzz_marker_csv_reader -max_total_time=30 CORPUS_DIR

#include "engine/trajectory/marker_csv.hpp"
#include "tests/fuzz/fuzz_targets.hpp"
#include "tests/fuzz/recording_checks.hpp"

namespace stewart::fuzz {

void markerCsvReader(Input data) {
  for (const double rate_hz : {0.0, 100.0}) {
    MarkerCsvOptions options;
    options.rate_hz = rate_hz;
    MarkerRecording recording;
    try {
      recording = parseMarkerCsv(asText(data), "fuzz.csv", options);
    } catch (const InputError&) {
      continue;
    }
    checkRecording(recording, "marker csv");
  }
}

}  // namespace stewart::fuzz
