#pragma once
// The fuzz targets: one function per reader, each taking one input. Bad input
// must end in stewart::InputError, which the target catches. Anything else
// escapes: another exception (a nlohmann::json exception, std::logic_error,
// std::bad_alloc: a check missing in a reader), a FuzzFinding (a broken
// invariant), or a sanitizer report. libFuzzer (libfuzzer_main.cpp, one binary
// per target) reports those as crashes; corpus_replay_test.cpp replays the
// regression corpus tests/fuzz/corpus/<target>/ through the same functions in
// the normal test build.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace stewart::fuzz {

// An invariant the code under test broke (not bad input).
class FuzzFinding : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

using Input = std::span<const std::uint8_t>;

inline std::string_view asText(Input data) {
  return {reinterpret_cast<const char*>(data.data()), data.size()};
}

// Bytes -> parseJsonDocument -> parseProject, the canonical serialisation
// round trip, and overrides applied to what parsed.
void projectLoader(Input data);
// Bytes -> parseC3d, then the marker frame of its first points.
void c3dReader(Input data);
// Text -> parseMarkerCsv (plain and Vicon layouts), then the marker frame.
void markerCsvReader(Input data);
// Text -> parsePoseTrace with two sets of units and an axis mapping, and by chosen columns.
void poseTraceReader(Input data);
// Text -> parseSurrogateSignal (classic layout, and by chosen columns) -> surrogateTrajectory.
void surrogateReader(Input data);
// Text -> gui::parseScript.
void guiScriptReader(Input data);

}  // namespace stewart::fuzz
