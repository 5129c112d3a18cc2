#include "engine/trajectory/surrogate.hpp"

#include <array>
#include <cmath>
#include <span>
#include <sstream>
#include <string_view>

#include "engine/core/input_file.hpp"
#include "engine/core/text_number.hpp"
#include "engine/trajectory/pose_trace.hpp"

namespace stewart {

namespace {

// Splits on `separators`, dropping empty fields (runs of blanks count once).
std::vector<std::string> splitOn(std::string_view line, const char* separators, bool keep_empty) {
  std::vector<std::string> fields;
  std::size_t pos = 0;
  while (true) {
    const auto end = line.find_first_of(separators, pos);
    std::string_view field = line.substr(pos, end == std::string_view::npos ? end : end - pos);
    while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.remove_suffix(1);
    if (keep_empty || !field.empty()) fields.emplace_back(field);
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return fields;
}

// Fields of one line by the rule in the header; decimal commas become points.
// `row_width` 2 is the classic layout, where a comma-only line must hold exactly one comma.
std::vector<std::string> surrogateFields(std::string_view line, const std::string& at, int row_width) {
  if (line.find_first_of("; \t") != std::string_view::npos) {
    // ';' fields may be empty ("1;;2"): keep them so the row is reported, not shifted.
    std::vector<std::string> fields =
        line.find(';') != std::string_view::npos ? splitOn(line, ";", true) : splitOn(line, " \t", false);
    for (std::string& f : fields)
      for (char& c : f)
        if (c == ',') c = '.';
    return fields;
  }
  const std::vector<std::string> fields = splitOn(line, ",", true);
  // A header (first field not a number) may have any commas; it is skipped, or reported by its field count.
  if (row_width == 2 && fields.size() > 2 && parseFiniteNumber(fields[0]))
    throw InputError(at + "ambiguous commas in \"" + std::string(line) +
                     "\": a comma-separated row must have exactly one comma (t,value with decimal points); "
                     "use ';' or a tab as separator to write decimal commas");
  return fields;
}

const std::string kTimeName = "t";
const std::string kValueName = "displacement";

}  // namespace

SurrogateSignal parseSurrogateSignal(std::istream& in, const std::string& source_name, const std::string& time_unit,
                                     const TraceColumns& columns) {
  const double time_scale = trace_text::timeUnitScale(time_unit, "surrogate time unit");
  trace_text::checkColumns(columns, std::span(&kValueName, 1), "surrogate columns");
  const std::array<int, 2> chosen{columns.time, columns.values[0]};
  const std::array<std::string, 2> names{kTimeName, kValueName};
  SurrogateSignal signal;
  bool header_allowed = !columns.header_rows;
  int previous_line = 0;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (trace_text::inHeaderRows(columns, line_number)) continue;
    const std::string_view text = trace_text::contentOf(line, line_number == 1);
    if (text.empty()) continue;
    const std::string at = trace_text::where(source_name, line_number);
    const std::vector<std::string> fields = columns.delimiter == TraceDelimiter::Auto
                                                ? surrogateFields(text, at, columns.row_width)
                                                : trace_text::splitFields(text, columns.delimiter);
    const bool header = header_allowed && !trace_text::holdsNumber(fields, columns.time);
    header_allowed = false;
    if (header) continue;
    if (columns.row_width > 0 && fields.size() != static_cast<std::size_t>(columns.row_width))
      throw InputError(at + "wrong number of fields in \"" + std::string(text) + "\": got " +
                       std::to_string(fields.size()) + ", expected " + std::to_string(columns.row_width) +
                       " (t, displacement)");
    const std::vector<double> row = trace_text::numbersInColumns(fields, chosen, names, at, text);
    const double t = row[0] * time_scale;
    if (!signal.times.empty() && !(t > signal.times.back()))
      throw InputError(at + "column " + std::to_string(columns.time) + " (t): time not strictly increasing: got \"" +
                       fields[columns.time - 1] + "\", expected a time after the one on line " +
                       std::to_string(previous_line));
    signal.times.push_back(t);
    signal.values.push_back(row[1]);
    previous_line = line_number;
  }
  if (signal.times.empty()) throw InputError(source_name + ": no data rows: expected at least one row t, displacement");
  return signal;
}

namespace {

// Scale to SI of the signal's declared unit, which must suit the axis (lengths on x, y, z, angles on rotations).
double valueUnitScale(const SurrogateOptions& options) {
  if (options.value_unit.empty()) return 1.0;
  static const char* const kAxisNames[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const std::string what = std::string("surrogate value unit on axis ") + kAxisNames[options.axis];
  return options.axis < kRoll ? trace_text::lengthUnitScale(options.value_unit, what)
                              : trace_text::angleUnitScale(options.value_unit, what);
}

}  // namespace

PoseTrajectory surrogateTrajectory(const SurrogateSignal& signal, const SurrogateOptions& options,
                                   const std::string& origin) {
  if (options.axis < kX || options.axis > kYaw)
    throw InputError("surrogate axis: got " + std::to_string(options.axis) + ", expected 0..5 (x .. yaw)");
  if (!std::isfinite(options.gain) || !std::isfinite(options.offset))
    throw InputError("surrogate gain and offset: expected finite numbers");
  const double gain = options.gain * valueUnitScale(options);
  PoseTrajectory trajectory;
  trajectory.origin = origin;
  trajectory.times = signal.times;
  trajectory.poses.reserve(signal.values.size());
  for (const double value : signal.values) {
    Pose pose = options.centre;
    pose[options.axis] += gain * value + options.offset;
    trajectory.poses.push_back(pose);
  }
  return trajectory;
}

PoseTrajectory readSurrogate(const std::filesystem::path& path, const SurrogateOptions& options) {
  std::istringstream in(readInputFile(path, "surrogate trace", kMaxRecordingFileBytes));
  const SurrogateSignal signal = parseSurrogateSignal(in, path.string(), options.time_unit, options.columns);
  return surrogateTrajectory(signal, options, path.string() + " surrogate");
}

}  // namespace stewart
