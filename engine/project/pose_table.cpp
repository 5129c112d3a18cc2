#include "engine/project/pose_table.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>

#include "engine/core/input_file.hpp"
#include "engine/core/resource_limits.hpp"
#include "engine/core/text_number.hpp"

namespace stewart {

namespace {

constexpr int kTimeColumn = -1;
constexpr int kIgnoredColumn = -2;  // read over, not parsed

struct Column {
  std::string name;  // as written in the header
  int index;         // pose index (kX..kYaw) or kTimeColumn
  double scale;      // to SI
};

struct UnitSuffix {
  std::string_view suffix;
  double scale;
};
constexpr std::array<UnitSuffix, 3> kTimeUnits{{{"", 1.0}, {"_s", 1.0}, {"_ms", 1e-3}}};
constexpr std::array<UnitSuffix, 4> kLengthUnits{{{"", 1.0}, {"_m", 1.0}, {"_mm", 1e-3}, {"_cm", 1e-2}}};
constexpr std::array<UnitSuffix, 3> kAngleUnits{{{"", 1.0}, {"_rad", 1.0}, {"_deg", std::numbers::pi / 180.0}}};
constexpr std::array<std::string_view, 7> kBaseNames{"t", "x", "y", "z", "roll", "pitch", "yaw"};

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

// Fields of a line: comma-separated if it has a comma, else whitespace-separated.
std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    while (true) {
      const auto comma = line.find(',', start);
      fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return fields;
  }
  std::size_t pos = 0;
  while (true) {
    pos = line.find_first_not_of(" \t\r", pos);
    if (pos == std::string_view::npos) break;
    const auto end = line.find_first_of(" \t\r", pos);
    fields.push_back(line.substr(pos, end == std::string_view::npos ? end : end - pos));
    if (end == std::string_view::npos) break;
    pos = end;
  }
  return fields;
}

class TableError {
 public:
  TableError(const std::string& source, int line) : prefix_(source + ":" + std::to_string(line) + ": ") {}
  [[noreturn]] void raise(const std::string& what) const { throw InputError(prefix_ + what); }

 private:
  std::string prefix_;
};

std::optional<Column> columnFromName(std::string_view name) {
  for (int base = 0; base < static_cast<int>(kBaseNames.size()); ++base) {
    const std::string_view stem = kBaseNames[base];
    if (name.substr(0, stem.size()) != stem) continue;
    const std::string_view suffix = name.substr(stem.size());
    const int index = base - 1;  // t -> kTimeColumn, x -> kX, ...
    const auto match = [&](auto const& units) -> std::optional<Column> {
      for (const UnitSuffix& u : units)
        if (suffix == u.suffix) return Column{std::string(name), index, u.scale};
      return std::nullopt;
    };
    std::optional<Column> c = index == kTimeColumn ? match(kTimeUnits)
                              : index <= kZ        ? match(kLengthUnits)
                                                   : match(kAngleUnits);
    if (c) return c;
  }
  return std::nullopt;
}

// Actuator columns written by the ik and trajectory jobs (q1_m, qd3_rad_per_s,
// qdd6_m_per_s2): "q", "qd" or "qdd", a leg number, then a unit suffix.
bool isActuatorColumn(std::string_view name) {
  for (std::string_view stem : {"qdd", "qd", "q"}) {
    if (name.substr(0, stem.size()) != stem) continue;
    std::size_t digits = stem.size();
    while (digits < name.size() && name[digits] >= '0' && name[digits] <= '9') ++digits;
    if (digits > stem.size() && digits < name.size() && name[digits] == '_') return true;
  }
  return false;
}

std::vector<Column> parseHeader(const std::vector<std::string_view>& fields, const TableError& error) {
  std::vector<Column> columns;
  std::array<bool, 7> seen{};
  for (std::size_t f = 0; f < fields.size(); ++f) {
    if (isActuatorColumn(fields[f])) {
      columns.push_back(Column{std::string(fields[f]), kIgnoredColumn, 0.0});
      continue;
    }
    const auto column = columnFromName(fields[f]);
    if (!column)
      error.raise(
          "header field " + std::to_string(f + 1) + ": unknown column: got \"" + std::string(fields[f]) +
          "\", expected one of t, x, y, z, roll, pitch, yaw with an optional unit suffix (t_s, t_ms, x_m, x_mm, "
          "x_cm, roll_rad, roll_deg, ...)");
    bool& dup = seen[column->index + 1];
    if (dup)
      error.raise("header field " + std::to_string(f + 1) + ": duplicate column: got \"" + std::string(fields[f]) +
                  "\", expected each of t, x, y, z, roll, pitch, yaw at most once");
    dup = true;
    columns.push_back(*column);
  }
  return columns;
}

}  // namespace

PoseTable parsePoseTable(std::istream& in, const std::string& source_name) {
  PoseTable table;
  std::vector<Column> columns;
  int previous_time_line = 0;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    std::string_view text(line);
    if (const auto hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
    if (trim(text).empty()) continue;
    const TableError error(source_name, line_number);
    const std::vector<std::string_view> fields = splitFields(text);
    if (columns.empty()) {
      columns = parseHeader(fields, error);
      continue;
    }
    if (fields.size() != columns.size())
      error.raise("wrong number of fields: got " + std::to_string(fields.size()) + ", expected " +
                  std::to_string(columns.size()) + " (one per header column)");
    Pose pose = Pose::Zero();
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (columns[f].index == kIgnoredColumn) continue;
      const auto value = parseFiniteNumber(fields[f]);
      if (!value)
        error.raise("column \"" + columns[f].name + "\" (field " + std::to_string(f + 1) + "): not a number: got \"" +
                    std::string(fields[f]) + "\", expected a decimal number");
      const double si = *value * columns[f].scale;
      if (columns[f].index != kTimeColumn) {
        pose[columns[f].index] = si;
        continue;
      }
      if (!table.times.empty() && !(si > table.times.back()))
        error.raise("column \"" + columns[f].name + "\": time not strictly increasing: got " + std::string(fields[f]) +
                    ", expected a time after the one on line " + std::to_string(previous_time_line));
      table.times.push_back(si);
      previous_time_line = line_number;
    }
    table.poses.push_back(pose);
    if (!ikPoses().accepts(static_cast<double>(table.poses.size())))
      error.raise(refusalText(ikPoses(), static_cast<double>(table.poses.size()), "the table up to here"));
  }
  if (columns.empty())
    throw InputError(source_name +
                     ": no header row: expected a line naming the columns (t, x, y, z, roll, pitch, yaw)");
  if (table.poses.empty())
    throw InputError(source_name + ": no data rows: expected at least one pose after the header");
  return table;
}

PoseTable readPoseTable(const std::filesystem::path& path) {
  std::istringstream in(readInputFile(path, "pose table", kMaxRecordingFileBytes));
  return parsePoseTable(in, path.string());
}

}  // namespace stewart
