// Fuzz target of the pose-trace reader: text -> parsePoseTrace in SI units,
// in mm/deg/ms with an axis mapping, and by chosen columns (three, ';'), then
// the trajectory's checks.
//
//   build-fuzz/tests/fuzz_pose_trace_reader -max_total_time=30 CORPUS_DIR

#include <sstream>
#include <string>

#include "engine/trajectory/pose_trace.hpp"
#include "tests/fuzz/fuzz_targets.hpp"
#include "tests/fuzz/recording_checks.hpp"

namespace stewart::fuzz {

void poseTraceReader(Input data) {
  PoseTraceOptions si;
  PoseTraceOptions mapped;
  mapped.length_unit = "mm";
  mapped.angle_unit = "deg";
  mapped.time_unit = "ms";
  mapped.axis_mapping = "x=-y, y=x, z=z";
  // A translation-only export read by its columns: t in column 2, x y z in 5, 4, 1, semicolons.
  PoseTraceOptions chosen;
  chosen.length_unit = "cm";
  chosen.columns = TraceColumns{2, {5, 4, 1}, 0, std::nullopt, TraceDelimiter::Semicolon};
  for (const PoseTraceOptions& options : {si, mapped, chosen}) {
    std::istringstream in{std::string(asText(data))};
    try {
      checkTrajectory(parsePoseTrace(in, "fuzz.txt", options), "pose trace");
    } catch (const InputError&) {
    }
  }
}

}  // namespace stewart::fuzz
