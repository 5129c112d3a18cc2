#pragma once
// 6-DoF pose traces: text files of measured or prescribed relative motion, one
// row `t x y z rx ry rz` per sample (e.g. a tumour or patient-surface trace in
// patient axes). Format:
//   - fields separated by commas, or by whitespace (spaces, tabs) if a line has no
//     comma (TraceDelimiter::Auto), or by the declared delimiter (trace_columns.hpp);
//   - '#' starts a comment (to the end of the line); blank lines, CR (CRLF files)
//     and a UTF-8 BOM are ignored;
//   - an optional header: a first non-comment line whose time field is not a
//     number is skipped (in the classic layout it must still have seven fields),
//     or exactly TraceColumns::header_rows lines when that is set;
//   - classic layout (the default): exactly seven fields per row, t x y z rx ry rz;
//     with chosen columns: any number of fields, t and 3 (x y z; no rotation) or
//     6 (x y z rx ry rz) values in the chosen ones (1-based), the others ignored;
//   - the chosen fields finite numbers; t strictly increasing.
// The units are DECLARED in the options, not read from the file (traces come
// from many tools with no common header convention).
//
// Axes: x y z are translations and rx ry rz rotations about the trace's own
// (source) axes, with R_source = Rz(rz) Ry(ry) Rx(rx) in those axes (the engine
// convention, engine/core/pose.hpp). An AxisMapping is a signed permutation P
// with v_platform = P v_source; positions map as P p and rotations as
// R_platform = P R_source P^T (the same physical rotation seen in platform axes).
//
// Output: pose = centre composed with the mapped trace sample:
//   position = centre position + P p_source   (the offset is in base axes),
//   rotation = R_centre * P R_source P^T       (rpy by rpyFromRotation, unwrapped
//                                              sample to sample so angles stay continuous).
// Errors are InputError naming the file, the line, the column and the bad text.

#include <array>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"
#include "engine/trajectory/pose_trajectory.hpp"
#include "engine/trajectory/trace_columns.hpp"

namespace stewart {

// Platform axis i (0 = x, 1 = y, 2 = z) is sign[i] times source axis source[i].
struct AxisMapping {
  std::array<int, 3> source{0, 1, 2};  // 0..2, a permutation
  std::array<int, 3> sign{1, 1, 1};    // +1 or -1

  // P with v_platform = P * v_source.
  Mat3 matrix() const;
};

// Parses "x=LR,y=-AP,z=SI": one term per platform axis x, y, z (each exactly
// once, any order, spaces allowed), the right side an optional sign and a source
// axis named as in `source_axes` (case-insensitive) or by its 1-based number
// ("x=1,y=-3,z=2"). Every source axis must be used once. "" is the identity.
// `what` names the option in error messages.
AxisMapping parseAxisMapping(std::string_view text, const std::vector<std::string>& source_axes = {"x", "y", "z"},
                             const std::string& what = "axis mapping");

// The classic layout: seven fields per row, t x y z rx ry rz.
inline TraceColumns classicPoseTraceColumns() {
  return TraceColumns{1, {2, 3, 4, 5, 6, 7}, 7, std::nullopt, TraceDelimiter::Auto};
}

struct PoseTraceOptions {
  std::string length_unit = "m";                        // "m", "cm", "mm"
  std::string angle_unit = "rad";                       // "rad", "deg"
  std::string time_unit = "s";                          // "s", "ms"
  std::vector<std::string> source_axes{"x", "y", "z"};  // names of the trace's axes, for axis_mapping
  std::string axis_mapping;                             // parseAxisMapping text; "" = identity
  // values: the columns of x y z (a translation-only trace) or x y z rx ry rz, in the trace's own axes.
  TraceColumns columns = classicPoseTraceColumns();
  Pose centre = Pose::Zero();  // usually the model's home pose
};

// Reads a pose trace file.
PoseTrajectory readPoseTrace(const std::filesystem::path& path, const PoseTraceOptions& options = {});

// Parses a pose trace from a stream; `source_name` names it in error messages.
PoseTrajectory parsePoseTrace(std::istream& in, const std::string& source_name, const PoseTraceOptions& options = {});

// Small text helpers shared by the trace readers (pose_trace.cpp, surrogate.cpp).
namespace trace_text {

// Scale to SI of a declared unit; InputError naming `what`, the unit and the accepted ones.
double lengthUnitScale(const std::string& unit, const std::string& what = "length unit");
double angleUnitScale(const std::string& unit, const std::string& what = "angle unit");
double timeUnitScale(const std::string& unit, const std::string& what = "time unit");

// Pose index (kX..kYaw) of "x", "y", "z", "roll", "pitch", "yaw"; InputError otherwise.
int poseAxisFromName(const std::string& name, const std::string& what = "pose axis");

// A line without a leading UTF-8 BOM (first line only), its '#' comment and surrounding blanks/CR.
std::string_view contentOf(std::string_view line, bool first_line);

// "<source>:<line>: " for error messages.
std::string where(const std::string& source, int line);

}  // namespace trace_text

}  // namespace stewart
