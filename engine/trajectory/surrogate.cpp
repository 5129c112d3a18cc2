#include "engine/trajectory/surrogate.hpp"

#include <cmath>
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
std::vector<std::string> surrogateFields(std::string_view line, const std::string& at) {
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
  if (fields.size() > 2 && parseFiniteNumber(fields[0]))
    throw InputError(at + "ambiguous commas in \"" + std::string(line) +
                     "\": a comma-separated row must have exactly one comma (t,value with decimal points); "
                     "use ';' or a tab as separator to write decimal commas");
  return fields;
}

}  // namespace

SurrogateSignal parseSurrogateSignal(std::istream& in, const std::string& source_name, const std::string& time_unit) {
  const double time_scale = trace_text::timeUnitScale(time_unit, "surrogate time unit");
  SurrogateSignal signal;
  bool header_allowed = true;
  int previous_line = 0;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    const std::string_view text = trace_text::contentOf(line, line_number == 1);
    if (text.empty()) continue;
    const std::string at = trace_text::where(source_name, line_number);
    const std::vector<std::string> fields = surrogateFields(text, at);
    const bool header = header_allowed && !parseFiniteNumber(fields[0]);
    header_allowed = false;
    if (header) continue;
    if (fields.size() != 2)
      throw InputError(at + "wrong number of fields in \"" + std::string(text) + "\": got " +
                       std::to_string(fields.size()) + ", expected 2 (t, displacement)");
    double row[2];
    for (int f = 0; f < 2; ++f) {
      const auto value = parseFiniteNumber(fields[f]);
      if (!value)
        throw InputError(at + "column " + std::to_string(f + 1) + (f == 0 ? " (t)" : " (displacement)") +
                         ": not a number: got \"" + fields[f] + "\", expected a finite decimal number");
      row[f] = *value;
    }
    const double t = row[0] * time_scale;
    if (!signal.times.empty() && !(t > signal.times.back()))
      throw InputError(at + "column 1 (t): time not strictly increasing: got \"" + fields[0] +
                       "\", expected a time after the one on line " + std::to_string(previous_line));
    signal.times.push_back(t);
    signal.values.push_back(row[1]);
    previous_line = line_number;
  }
  if (signal.times.empty()) throw InputError(source_name + ": no data rows: expected at least one row t, displacement");
  return signal;
}

PoseTrajectory surrogateTrajectory(const SurrogateSignal& signal, const SurrogateOptions& options,
                                   const std::string& origin) {
  if (options.axis < kX || options.axis > kYaw)
    throw InputError("surrogate axis: got " + std::to_string(options.axis) + ", expected 0..5 (x .. yaw)");
  if (!std::isfinite(options.gain) || !std::isfinite(options.offset))
    throw InputError("surrogate gain and offset: expected finite numbers");
  PoseTrajectory trajectory;
  trajectory.origin = origin;
  trajectory.times = signal.times;
  trajectory.poses.reserve(signal.values.size());
  for (const double value : signal.values) {
    Pose pose = options.centre;
    pose[options.axis] += options.gain * value + options.offset;
    trajectory.poses.push_back(pose);
  }
  return trajectory;
}

PoseTrajectory readSurrogate(const std::filesystem::path& path, const SurrogateOptions& options) {
  std::istringstream in(readInputFile(path, "surrogate trace", kMaxRecordingFileBytes));
  const SurrogateSignal signal = parseSurrogateSignal(in, path.string(), options.time_unit);
  return surrogateTrajectory(signal, options, path.string() + " surrogate");
}

}  // namespace stewart
