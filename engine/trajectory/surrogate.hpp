#pragma once
// 1-D surrogate traces: a breathing belt, spirometer or camera signal, one
// `t, displacement` pair per row, mapped onto ONE pose coordinate around a
// centre pose (typically the model's home):
//   pose(t) = centre, with pose[axis] += gain * value(t) + offset.
// `gain` converts the signal unit to m (x, y, z) or rad (roll, pitch, yaw).
//
// Format (exports from clinical and spreadsheet tools):
//   - a UTF-8 BOM, CR (CRLF files), blank lines and '#' comments are ignored;
//   - an optional header: a first non-comment line whose first field is not a number
//     (its separators are not checked: "time,belt,mm" is fine);
//   - separators and decimal commas, decided per line:
//       * a line with a ';' or a tab, or two whitespace-separated tokens, is split on
//         ';', tabs and spaces, and any ',' in a field is a decimal comma ("0;0,125",
//         "0,5\t0,125", "0,5 0,125");
//       * otherwise ',' is the separator and the line must have exactly one comma
//         ("0.5,0.125"). A comma-only line like "1,5,2,5" is ambiguous (1.5 and 2.5?
//         1, 5 and 2, 5?) and rejected: use ';' or a tab with decimal commas;
//   - exactly two finite numbers per row; t strictly increasing.
// Errors are InputError naming the file, the line and the bad text.

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"
#include "engine/trajectory/pose_trajectory.hpp"

namespace stewart {

// The raw signal as read: times [s], values in the signal's own unit.
struct SurrogateSignal {
  std::vector<double> times;
  std::vector<double> values;
};

struct SurrogateOptions {
  int axis = kZ;                // pose index kX..kYaw (trace_text::poseAxisFromName parses a name)
  double gain = 1.0;            // signal unit -> m or rad
  double offset = 0.0;          // m or rad, added after the gain
  std::string time_unit = "s";  // "s" or "ms"
  Pose centre = Pose::Zero();
};

// Parses a surrogate signal; `source_name` names it in error messages.
SurrogateSignal parseSurrogateSignal(std::istream& in, const std::string& source_name,
                                     const std::string& time_unit = "s");

// The signal mapped onto options.axis around options.centre.
PoseTrajectory surrogateTrajectory(const SurrogateSignal& signal, const SurrogateOptions& options,
                                   const std::string& origin = "surrogate");

// Reads a surrogate file and maps it (parseSurrogateSignal + surrogateTrajectory).
PoseTrajectory readSurrogate(const std::filesystem::path& path, const SurrogateOptions& options = {});

}  // namespace stewart
