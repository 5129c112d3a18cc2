#pragma once
// 1-D surrogate traces: a breathing belt, spirometer or camera signal, one
// `t, displacement` pair per row, mapped onto ONE pose coordinate around a
// centre pose (typically the model's home):
//   pose(t) = centre, with pose[axis] += gain * value(t) + offset.
// `gain` converts the signal unit to m (x, y, z) or rad (roll, pitch, yaw), or,
// when the signal's unit is declared (value_unit), is a plain factor on top.
//
// Format (exports from clinical and spreadsheet tools):
//   - a UTF-8 BOM, CR (CRLF files), blank lines and '#' comments are ignored;
//   - an optional header: a first non-comment line whose time field is missing or
//     not a number (its separators are not checked: "time,belt,mm" is fine), or
//     exactly TraceColumns::header_rows lines skipped when that is set;
//   - separators and decimal commas, decided per line (TraceDelimiter::Auto):
//       * a line with a ';' or a tab, or two whitespace-separated tokens, is split on
//         ';', tabs and spaces, and any ',' in a field is a decimal comma ("0;0,125",
//         "0,5\t0,125", "0,5 0,125");
//       * otherwise ',' is the separator. In the classic two-field layout the line
//         must have exactly one comma ("0.5,0.125"): a comma-only line like "1,5,2,5"
//         is ambiguous (1.5 and 2.5? 1, 5 and 2, 5?) and rejected: use ';' or a tab
//         with decimal commas. With chosen columns (row_width 0) a comma-only line is
//         a CSV row with decimal points ("0.5,12,1.25,...");
//     or split on the declared delimiter (trace_columns.hpp). A CSV with blanks
//     after its commas ("0.5, 0.125") is split on the blanks by the rule above:
//     declare TraceDelimiter::Comma for it;
//   - classic layout (the default): exactly two fields per row, t then the value;
//     with chosen columns: any number of fields, t and the value in the chosen
//     ones (1-based), the others ignored;
//   - the two chosen fields finite numbers; t strictly increasing.
// Errors are InputError naming the file, the line and the bad text.

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"
#include "engine/trajectory/pose_trajectory.hpp"
#include "engine/trajectory/trace_columns.hpp"

namespace stewart {

// The raw signal as read: times [s], values in the signal's own unit.
struct SurrogateSignal {
  std::vector<double> times;
  std::vector<double> values;
};

// The classic layout: two fields per row, t in column 1 and the value in column 2.
inline TraceColumns classicSurrogateColumns() {
  return TraceColumns{1, {2}, 2, std::nullopt, TraceDelimiter::Auto};
}

struct SurrogateOptions {
  int axis = kZ;                // pose index kX..kYaw (trace_text::poseAxisFromName parses a name)
  double gain = 1.0;            // signal unit -> m or rad; with a value_unit, a plain factor
  double offset = 0.0;          // m or rad, added after the gain
  std::string time_unit = "s";  // "s" or "ms"
  // The unit the signal is recorded in: "m", "cm", "mm" on x, y, z; "rad",
  // "deg" on roll, pitch, yaw. "" (the default): the signal has no declared
  // unit and `gain` converts it.
  std::string value_unit;
  TraceColumns columns = classicSurrogateColumns();  // values: the one column of the signal
  Pose centre = Pose::Zero();
};

// Parses a surrogate signal; `source_name` names it in error messages.
// `columns` chooses the time and value fields (exactly one value column).
SurrogateSignal parseSurrogateSignal(std::istream& in, const std::string& source_name,
                                     const std::string& time_unit = "s",
                                     const TraceColumns& columns = classicSurrogateColumns());

// The signal mapped onto options.axis around options.centre:
// pose[axis] += gain * value * (scale of value_unit to SI) + offset.
PoseTrajectory surrogateTrajectory(const SurrogateSignal& signal, const SurrogateOptions& options,
                                   const std::string& origin = "surrogate");

// Reads a surrogate file and maps it (parseSurrogateSignal + surrogateTrajectory).
PoseTrajectory readSurrogate(const std::filesystem::path& path, const SurrogateOptions& options = {});

}  // namespace stewart
