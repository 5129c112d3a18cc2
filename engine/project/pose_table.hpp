#pragma once
// Pose tables: text files of platform poses, one per row, for IK jobs and
// trajectories. Format (docs/PROJECT_FORMAT.md, "Pose tables"):
//   - fields separated by commas, or by whitespace if a line has no comma;
//   - '#' starts a comment (to the end of the line); blank lines are skipped;
//   - the first other line is a header naming columns from t, x, y, z, roll,
//     pitch, yaw, each optionally with a unit suffix: t/t_s/t_ms, x/x_m/x_mm
//     (likewise y, z), roll/roll_rad/roll_deg (likewise pitch, yaw). Bare names
//     are SI (s, m, rad);
//   - missing pose columns are 0; t is optional, and strictly increasing if present;
//   - actuator columns as the ik and trajectory jobs write them (q<i>_<unit>,
//     qd<i>_<unit>, qdd<i>_<unit>) are skipped, so their CSV files read back as poses.
// Errors are InputError naming the file, the line, the column and the bad text.

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"

namespace stewart {

struct PoseTable {
  std::vector<double> times;  // s; empty if the table has no t column
  std::vector<Pose> poses;    // SI: m and rad
};

// Reads a pose table file.
PoseTable readPoseTable(const std::filesystem::path& path);

// Parses a pose table from a stream; `source_name` names it in error messages.
PoseTable parsePoseTable(std::istream& in, const std::string& source_name);

}  // namespace stewart
