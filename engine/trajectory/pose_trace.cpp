#include "engine/trajectory/pose_trace.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <span>
#include <sstream>
#include <utility>

#include "engine/core/input_file.hpp"
#include "engine/core/text_number.hpp"

namespace stewart {

namespace trace_text {

namespace {

using UnitTable = std::vector<std::pair<std::string, double>>;

double unitScale(const std::string& unit, const UnitTable& table, const std::string& what) {
  for (const auto& [name, scale] : table)
    if (unit == name) return scale;
  std::string accepted;
  for (const auto& entry : table) accepted += (accepted.empty() ? "\"" : ", \"") + entry.first + "\"";
  throw InputError(what + ": unknown unit \"" + unit + "\", expected one of " + accepted);
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

}  // namespace

double lengthUnitScale(const std::string& unit, const std::string& what) {
  return unitScale(unit, {{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}}, what);
}

double angleUnitScale(const std::string& unit, const std::string& what) {
  return unitScale(unit, {{"rad", 1.0}, {"deg", std::numbers::pi / 180.0}}, what);
}

double timeUnitScale(const std::string& unit, const std::string& what) {
  return unitScale(unit, {{"s", 1.0}, {"ms", 1e-3}}, what);
}

int poseAxisFromName(const std::string& name, const std::string& what) {
  static const std::array<std::string, 6> kNames{"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i)
    if (lower(name) == kNames[i]) return i;
  throw InputError(what + ": unknown axis \"" + name + "\", expected one of x, y, z, roll, pitch, yaw");
}

std::string_view contentOf(std::string_view line, bool first_line) {
  if (first_line && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
  if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = line.find_last_not_of(" \t\r");
  return line.substr(first, last - first + 1);
}

std::string where(const std::string& source, int line) {
  return source + ":" + std::to_string(line) + ": ";
}

}  // namespace trace_text

Mat3 AxisMapping::matrix() const {
  Mat3 P = Mat3::Zero();
  for (int i = 0; i < 3; ++i) P(i, source[i]) = sign[i];
  return P;
}

namespace {

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string lowerCase(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

// Source axis index of `name`: a name from `source_axes` or a 1-based number; -1 if neither.
int sourceAxisIndex(std::string_view name, const std::vector<std::string>& source_axes) {
  for (int i = 0; i < static_cast<int>(source_axes.size()) && i < 3; ++i)
    if (lowerCase(name) == lowerCase(source_axes[i])) return i;
  if (name == "1" || name == "2" || name == "3") return name[0] - '1';
  return -1;
}

std::string axisNames(const std::vector<std::string>& source_axes) {
  std::string names;
  for (const auto& n : source_axes) names += n + ", ";
  return names + "or 1, 2, 3";
}

}  // namespace

AxisMapping parseAxisMapping(std::string_view text, const std::vector<std::string>& source_axes,
                             const std::string& what) {
  AxisMapping mapping;
  if (trimmed(text).empty()) return mapping;
  if (source_axes.size() != 3)
    throw InputError(what + ": expected three source axis names, got " + std::to_string(source_axes.size()));
  std::array<bool, 3> platform_seen{}, source_seen{};
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string_view term = trimmed(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
    const auto bad = [&](const std::string& why) -> InputError {
      return InputError(what + " \"" + std::string(text) + "\": term \"" + std::string(term) + "\": " + why);
    };
    const auto eq = term.find('=');
    if (eq == std::string_view::npos) throw bad("expected <platform axis>=<[-]source axis>, e.g. y=-AP");
    const std::string platform = lowerCase(trimmed(term.substr(0, eq)));
    if (platform != "x" && platform != "y" && platform != "z") throw bad("platform axis must be x, y or z");
    const int p = platform[0] - 'x';
    if (platform_seen[p]) throw bad("platform axis " + platform + " mapped twice");
    std::string_view rhs = trimmed(term.substr(eq + 1));
    int sign = 1;
    if (!rhs.empty() && (rhs.front() == '-' || rhs.front() == '+')) {
      sign = rhs.front() == '-' ? -1 : 1;
      rhs = trimmed(rhs.substr(1));
    }
    const int s = sourceAxisIndex(rhs, source_axes);
    if (s < 0) throw bad("unknown source axis \"" + std::string(rhs) + "\", expected " + axisNames(source_axes));
    if (source_seen[s]) throw bad("source axis " + source_axes[s] + " used twice");
    platform_seen[p] = source_seen[s] = true;
    mapping.source[p] = s;
    mapping.sign[p] = sign;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  for (int p = 0; p < 3; ++p)
    if (!platform_seen[p])
      throw InputError(what + " \"" + std::string(text) + "\": platform axis " + std::string(1, char('x' + p)) +
                       " not mapped, expected one term for each of x, y, z");
  return mapping;
}

namespace {

const std::array<std::string, 7> kTraceColumnNames{"t", "x", "y", "z", "rx", "ry", "rz"};

// Fields of a line: comma-separated if it has a comma, else whitespace-separated.
std::vector<std::string> traceFields(std::string_view line) {
  std::vector<std::string> fields;
  const bool commas = line.find(',') != std::string_view::npos;
  const char* separators = commas ? "," : " \t";
  std::size_t pos = 0;
  while (true) {
    const auto end = line.find_first_of(separators, pos);
    const auto field = trimmed(line.substr(pos, end == std::string_view::npos ? end : end - pos));
    if (commas || !field.empty()) fields.emplace_back(field);
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return fields;
}

// The angle closest to `previous` that equals `angle` modulo 2 pi.
double unwrapNear(double angle, double previous) {
  return angle + 2.0 * std::numbers::pi * std::round((previous - angle) / (2.0 * std::numbers::pi));
}

struct TraceScales {
  double time, length, angle;
};

TraceScales scalesOf(const PoseTraceOptions& options) {
  return {trace_text::timeUnitScale(options.time_unit, "pose trace time unit"),
          trace_text::lengthUnitScale(options.length_unit, "pose trace length unit"),
          trace_text::angleUnitScale(options.angle_unit, "pose trace angle unit")};
}

// The pose of one mapped trace sample (see the header for the composition).
Pose composedPose(const std::array<double, 6>& sample, const Mat3& P, const Pose& centre, const Pose* previous) {
  const Vec3 p = P * Vec3(sample[0], sample[1], sample[2]);
  const Mat3 R_source = rotationFromRpy(sample[3], sample[4], sample[5]);
  const Mat3 R = rotationOf(centre) * P * R_source * P.transpose();
  Vec3 rpy = rpyFromRotation(R);
  if (previous)
    for (int i = 0; i < 3; ++i) rpy[i] = unwrapNear(rpy[i], (*previous)[kRoll + i]);
  Pose pose;
  pose << centre.head<3>() + p, rpy;
  return pose;
}

// The time column, then the value columns, and their names for messages.
struct ChosenColumns {
  std::vector<int> columns;
  std::vector<std::string> names;
};

ChosenColumns chosenColumns(const TraceColumns& columns) {
  const std::size_t count = columns.values.size();
  if (count != 3 && count != 6)
    throw InputError("pose trace columns: got " + std::to_string(count) +
                     " value columns, expected 3 (x y z) or 6 (x y z rx ry rz)");
  ChosenColumns chosen;
  chosen.names.assign(kTraceColumnNames.begin(), kTraceColumnNames.begin() + 1 + static_cast<std::ptrdiff_t>(count));
  trace_text::checkColumns(columns, std::span(chosen.names).subspan(1), "pose trace columns");
  chosen.columns.push_back(columns.time);
  chosen.columns.insert(chosen.columns.end(), columns.values.begin(), columns.values.end());
  return chosen;
}

}  // namespace

PoseTrajectory parsePoseTrace(std::istream& in, const std::string& source_name, const PoseTraceOptions& options) {
  const TraceScales scales = scalesOf(options);
  const Mat3 P = parseAxisMapping(options.axis_mapping, options.source_axes, "pose trace axis mapping").matrix();
  const TraceColumns& columns = options.columns;
  const ChosenColumns chosen = chosenColumns(columns);
  PoseTrajectory trajectory;
  trajectory.origin = source_name + " pose trace";
  bool header_allowed = !columns.header_rows;
  int previous_line = 0;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (trace_text::inHeaderRows(columns, line_number)) continue;
    const std::string_view text = trace_text::contentOf(line, line_number == 1);
    if (text.empty()) continue;
    const std::string at = trace_text::where(source_name, line_number);
    const std::vector<std::string> fields = columns.delimiter == TraceDelimiter::Auto
                                                ? traceFields(text)
                                                : trace_text::splitFields(text, columns.delimiter);
    if (columns.row_width > 0 && fields.size() != static_cast<std::size_t>(columns.row_width))
      throw InputError(at + "wrong number of fields: got " + std::to_string(fields.size()) + ", expected " +
                       std::to_string(columns.row_width) + " (t x y z rx ry rz)");
    const bool header = header_allowed && !trace_text::holdsNumber(fields, columns.time);
    header_allowed = false;
    if (header) continue;
    const std::vector<double> row = trace_text::numbersInColumns(fields, chosen.columns, chosen.names, at, text);
    const double t = row[0] * scales.time;
    if (!trajectory.times.empty() && !(t > trajectory.times.back()))
      throw InputError(at + "column " + std::to_string(columns.time) + " (t): time not strictly increasing: got \"" +
                       fields[columns.time - 1] + "\", expected a time after the one on line " +
                       std::to_string(previous_line));
    std::array<double, 6> sample{};
    for (std::size_t v = 1; v < row.size(); ++v) sample[v - 1] = row[v] * (v <= 3 ? scales.length : scales.angle);
    const Pose* previous = trajectory.poses.empty() ? nullptr : &trajectory.poses.back();
    trajectory.poses.push_back(composedPose(sample, P, options.centre, previous));
    trajectory.times.push_back(t);
    previous_line = line_number;
  }
  if (trajectory.times.empty())
    throw InputError(source_name + ": no data rows: expected at least one row t x y z rx ry rz");
  return trajectory;
}

PoseTrajectory readPoseTrace(const std::filesystem::path& path, const PoseTraceOptions& options) {
  std::istringstream in(readInputFile(path, "pose trace", kMaxRecordingFileBytes));
  return parsePoseTrace(in, path.string(), options);
}

}  // namespace stewart
