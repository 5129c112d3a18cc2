#include "engine/trajectory/marker_csv.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "engine/core/input_file.hpp"

namespace stewart {

namespace {

constexpr std::string_view kBom = "\xEF\xBB\xBF";
constexpr std::array<std::string_view, 5> kViconSections{"Trajectories", "Devices", "Model Outputs", "Joints",
                                                         "Segments"};
constexpr std::string_view kAxisNames[3] = {"X", "Y", "Z"};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Line {
  std::string_view text;
  int number = 0;  // 1-based
};

// Lines of a buffer, '\n' or "\r\n" terminated.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(Line& line) {
    if (pos_ >= text_.size()) return false;
    const char* start = text_.data() + pos_;
    const std::size_t rest = text_.size() - pos_;
    const void* newline = std::memchr(start, '\n', rest);
    const std::size_t length = newline ? static_cast<std::size_t>(static_cast<const char*>(newline) - start) : rest;
    pos_ += length + (newline ? 1 : 0);
    std::string_view s(start, length);
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    line = {s, ++number_};
    return true;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

// A cell without surrounding spaces and double quotes.
std::string_view cleanCell(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = trim(s.substr(1, s.size() - 2));
  return s;
}

bool isBlank(std::string_view line) {
  return trim(line).empty();
}

// Splits a line at commas outside double quotes; cells are cleaned.
void splitCells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  if (line.find('"') == std::string_view::npos) {
    const char* p = line.data();
    const char* end = p + line.size();
    while (true) {
      const char* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
      if (comma == nullptr) {
        cells.push_back(cleanCell(std::string_view(p, static_cast<std::size_t>(end - p))));
        return;
      }
      cells.push_back(cleanCell(std::string_view(p, static_cast<std::size_t>(comma - p))));
      p = comma + 1;
    }
  }
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') {
      quoted = !quoted;
    } else if (line[i] == ',' && !quoted) {
      cells.push_back(cleanCell(line.substr(start, i - start)));
      start = i + 1;
    }
  }
  cells.push_back(cleanCell(line.substr(start)));
}

void dropTrailingEmpty(std::vector<std::string_view>& cells, std::size_t keep) {
  while (cells.size() > keep && cells.back().empty()) cells.pop_back();
}

bool allEmpty(const std::vector<std::string_view>& cells) {
  return std::all_of(cells.begin(), cells.end(), [](std::string_view c) { return c.empty(); });
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && lower(a) == lower(b);
}

std::string inQuotes(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('"');
  out.append(s);
  out.push_back('"');
  return out;
}

enum class Cell { kNumber, kMissing, kBad };

// A sample cell: a finite number, or missing (empty, NaN), or bad.
Cell parseSample(std::string_view s, double& value) {
  if (s.empty()) return Cell::kMissing;
  const char* begin = s.data();
  const char* end = begin + s.size();
  if (*begin == '+') {
    ++begin;
    if (begin == end || *begin == '-' || *begin == '+') return Cell::kBad;
  }
  const auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc() && stop == end) {
    if (std::isfinite(value)) return Cell::kNumber;
    return std::isnan(value) ? Cell::kMissing : Cell::kBad;
  }
  return Cell::kBad;
}

std::optional<double> unitScale(std::string_view unit) {
  if (unit == "mm") return 1e-3;
  if (unit == "cm") return 1e-2;
  if (unit == "m") return 1.0;
  return std::nullopt;
}

[[noreturn]] void failLine(const std::string& source, int line, const std::string& what) {
  throw InputError(source + ": line " + std::to_string(line) + ": " + what);
}

[[noreturn]] void failCell(const std::string& source, int line, std::string_view column, const std::string& what) {
  throw InputError(source + ": line " + std::to_string(line) + ", column " + inQuotes(column) + ": " + what);
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// "M01 X" -> ("M01", 0); nullopt if the cell does not end in a separator and an axis letter.
struct AxisCell {
  std::string_view name;
  int axis;
};
std::optional<AxisCell> splitAxis(std::string_view cell) {
  if (cell.size() < 3) return std::nullopt;
  const char last = static_cast<char>(std::toupper(static_cast<unsigned char>(cell.back())));
  if (last < 'X' || last > 'Z') return std::nullopt;
  const char separator = cell[cell.size() - 2];
  if (std::string_view(" _.:-").find(separator) == std::string_view::npos) return std::nullopt;
  const std::string_view name = trim(cell.substr(0, cell.size() - 2));
  if (name.empty()) return std::nullopt;
  return AxisCell{name, last - 'X'};
}

// Frame numbers, sub-frames, times, sample indices: columns a reader may skip.
bool isFrameOrTimeColumn(std::string_view cell) {
  std::string n;
  for (char c : cell)
    if (std::isalnum(static_cast<unsigned char>(c)))
      n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (n == "t" || n == "ts" || n == "tms" || n == "sample" || n == "samples" || n == "sampleno" || n == "index" ||
      n == "field" || n == "fieldno")
    return true;
  return n.starts_with("time") || n.starts_with("frame") || n.starts_with("subframe");
}

std::string_view firstCell(std::string_view line) {
  const auto comma = line.find(',');
  return cleanCell(comma == std::string_view::npos ? line : line.substr(0, comma));
}

// The Vicon section a line opens ("Trajectories", ...), or empty.
std::string_view viconSectionName(std::string_view line) {
  const std::string_view first = firstCell(line);
  for (std::string_view section : kViconSections) {
    if (!equalsIgnoreCase(first, section)) continue;
    const auto comma = line.find(',');
    if (comma == std::string_view::npos) return section;
    std::string_view rest = line.substr(comma);
    return rest.find_first_not_of(", \t\r\"") == std::string_view::npos ? section : std::string_view{};
  }
  return {};
}

std::string_view withoutBom(std::string_view text) {
  if (text.starts_with(kBom)) text.remove_prefix(kBom.size());
  return text;
}

struct MarkerColumns {
  std::array<int, 3> column;    // cell index of X, Y, Z
  std::array<double, 3> scale;  // to metres
};

// Fills one frame of samples from the cells of a data row; returns the number of missing samples.
int readFrame(const std::vector<std::string_view>& cells, const std::vector<MarkerColumns>& markers,
              const std::vector<std::string>& column_names, const std::string& source, int line,
              std::vector<Vec3>& positions, std::vector<std::uint8_t>& valid) {
  int missing = 0;
  for (const MarkerColumns& marker : markers) {
    Vec3 p;
    bool ok = true;
    for (int axis = 0; axis < 3; ++axis) {
      const int c = marker.column[axis];
      double v = 0.0;
      switch (parseSample(cells[c], v)) {
        case Cell::kNumber:
          p[axis] = v * marker.scale[axis];
          break;
        case Cell::kMissing:
          ok = false;
          break;
        case Cell::kBad:
          failCell(source, line, column_names[c], "expected a number, got " + inQuotes(cells[c]));
      }
    }
    if (!ok) {
      p.setConstant(kNaN);
      ++missing;
    }
    positions.push_back(p);
    valid.push_back(ok ? 1 : 0);
  }
  return missing;
}

void appendMissingFrames(std::size_t frames, std::size_t marker_count, std::vector<Vec3>& positions,
                         std::vector<std::uint8_t>& valid) {
  positions.insert(positions.end(), frames * marker_count, Vec3::Constant(kNaN));
  valid.insert(valid.end(), frames * marker_count, 0);
}

void checkRowSize(std::vector<std::string_view>& cells, std::size_t expected, const std::string& source, int line,
                  int header_line) {
  dropTrailingEmpty(cells, expected);
  if (cells.size() != expected)
    failLine(source, line,
             std::to_string(cells.size()) + " cells, expected " + std::to_string(expected) +
                 " as in the header (line " + std::to_string(header_line) + ")");
}

MarkerRecording parsePlain(std::string_view text, const std::string& source, const MarkerCsvOptions& options,
                           double scale, MarkerCsvDetails& details) {
  LineReader lines(text);
  Line header;
  bool found = false;
  while (lines.next(header))
    if (!isBlank(header.text)) {
      found = true;
      break;
    }
  if (!found)
    failLine(source, std::max(header.number, 1), "empty file, expected a header row of NAME X, NAME Y, NAME Z columns");

  std::vector<std::string_view> cells;
  splitCells(header.text, cells);
  dropTrailingEmpty(cells, 0);
  const std::size_t column_count = cells.size();
  std::vector<std::string> column_names(cells.begin(), cells.end());

  if (std::none_of(cells.begin(), cells.end(), [](std::string_view c) { return splitAxis(c).has_value(); }))
    failLine(source, header.number,
             "the header has no NAME X, NAME Y, NAME Z column triplets (the first line must be a header row such as "
             "\"M01 X,M01 Y,M01 Z,...\"), got " +
                 inQuotes(header.text.substr(0, 80)));

  MarkerRecording recording;
  recording.source = source;
  std::vector<MarkerColumns> markers;
  std::set<std::string, std::less<>> seen;
  for (std::size_t c = 0; c < column_count;) {
    const std::string_view cell = cells[c];
    const auto axis = splitAxis(cell);
    if (axis && axis->axis == 0) {
      const std::string name(axis->name);
      for (int k = 1; k <= 2; ++k) {
        const auto next = c + k < column_count ? splitAxis(cells[c + k]) : std::nullopt;
        if (!next || next->name != axis->name || next->axis != k)
          failCell(source, header.number, cell,
                   "expected " + inQuotes(name + " " + std::string(kAxisNames[k])) + " in column " +
                       std::to_string(c + k + 1) + " (columns come in X, Y, Z triplets), got " +
                       inQuotes(c + k < column_count ? cells[c + k] : std::string_view("end of line")));
      }
      if (!seen.insert(name).second)
        failCell(source, header.number, cell, "marker " + inQuotes(name) + " appears twice in the header");
      const int ci = static_cast<int>(c);
      markers.push_back({{ci, ci + 1, ci + 2}, {scale, scale, scale}});
      recording.marker_names.push_back(name);
      c += 3;
    } else if (isFrameOrTimeColumn(cell)) {
      details.ignored_columns.emplace_back(cell);
      ++c;
    } else if (axis) {
      failCell(
          source, header.number, cell,
          "expected " + inQuotes(std::string(axis->name) + " X") + " before it (columns come in X, Y, Z triplets)");
    } else {
      failCell(source, header.number, cell.empty() ? std::string_view("(empty)") : cell,
               "column " + std::to_string(c + 1) +
                   " is neither part of a NAME X, NAME Y, NAME Z triplet nor a frame or time column");
    }
  }

  // Only the rate check needs the header; it names the header's line.
  if (!(options.rate_hz > 0.0))
    throw InputError(source +
                     ": the sampling rate must be given (a rate > 0 Hz): a plain marker CSV (header "
                     "on line " +
                     std::to_string(header.number) + ") does not state its sampling rate");
  recording.rate_hz = options.rate_hz;

  const std::size_t marker_count = markers.size();
  const std::size_t expected_frames = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  recording.positions.reserve(expected_frames * marker_count);
  recording.valid.reserve(expected_frames * marker_count);

  std::size_t pending_empty_rows = 0;  // rows of nothing but commas: dropped at the end of the file
  Line row;
  while (lines.next(row)) {
    if (isBlank(row.text)) continue;
    splitCells(row.text, cells);
    checkRowSize(cells, column_count, source, row.number, header.number);
    if (allEmpty(cells)) {
      ++pending_empty_rows;
      continue;
    }
    if (pending_empty_rows > 0) {
      appendMissingFrames(pending_empty_rows, marker_count, recording.positions, recording.valid);
      details.missing_samples += static_cast<int>(pending_empty_rows * marker_count);
      pending_empty_rows = 0;
    }
    details.missing_samples +=
        readFrame(cells, markers, column_names, source, row.number, recording.positions, recording.valid);
  }
  if (recording.positions.empty()) failLine(source, header.number, "the header is not followed by any data rows");

  details.layout = MarkerCsvLayout::kPlain;
  details.full_names = recording.marker_names;
  details.subjects.assign(marker_count, "");
  details.file_length_unit = options.length_unit;
  return recording;
}

MarkerRecording parseVicon(std::string_view text, const std::string& source, const MarkerCsvOptions& options,
                           MarkerCsvDetails& details) {
  LineReader lines(text);
  Line line;
  std::vector<std::string> sections;
  bool found = false;
  while (lines.next(line)) {
    const std::string_view section = viconSectionName(line.text);
    if (section.empty()) continue;
    if (section == "Trajectories") {
      found = true;
      break;
    }
    sections.emplace_back(section);
  }
  if (!found) {
    std::string list;
    for (const auto& s : sections) list += (list.empty() ? "" : ", ") + s;
    throw InputError(source + ": Vicon CSV has no Trajectories section (sections found: " + list + ")");
  }
  const int section_line = line.number;

  const auto nextLine = [&](const char* what) {
    const bool got = lines.next(line);
    if (!got || isBlank(line.text))
      failLine(source, got ? line.number : line.number + 1,
               std::string("expected ") + what + " of the Trajectories section (line " + std::to_string(section_line) +
                   "), got " + (got ? "an empty line" : "the end of the file"));
    return line;
  };

  // Rate line.
  const Line rate_line = nextLine("the rate in Hz");
  const std::string_view rate_text = firstCell(rate_line.text);
  double file_rate = 0.0;
  if (parseSample(rate_text, file_rate) != Cell::kNumber || !(file_rate > 0.0))
    failLine(source, rate_line.number, "expected the Trajectories rate in Hz, got " + inQuotes(rate_text));
  if (!(file_rate <= kMaxMarkerRateHz))
    failLine(source, rate_line.number,
             "the Trajectories rate is " + formatNumber(file_rate) + " Hz, expected a rate in (0, " +
                 formatNumber(kMaxMarkerRateHz) + "] Hz");
  if (options.rate_hz > 0.0 && std::abs(options.rate_hz - file_rate) > 1e-9 * file_rate)
    failLine(source, rate_line.number,
             "the file's rate is " + formatNumber(file_rate) + " Hz but the rate given is " +
                 formatNumber(options.rate_hz) + " (give 0 to use the file's rate)");

  const Line names_line = nextLine("the marker names row");
  const Line axes_line = nextLine("the \"Frame,Sub Frame,X,Y,Z,...\" row");
  const Line units_line = nextLine("the units row");

  std::vector<std::string_view> axes, names, units;
  splitCells(axes_line.text, axes);
  splitCells(names_line.text, names);
  splitCells(units_line.text, units);
  dropTrailingEmpty(axes, 0);
  if (axes.empty() || !equalsIgnoreCase(axes[0], "Frame"))
    failLine(source, axes_line.number,
             "expected the \"Frame,Sub Frame,X,Y,Z,...\" row, got " + inQuotes(axes_line.text.substr(0, 80)));
  const std::size_t column_count = axes.size();
  std::size_t first_data = 1;
  while (first_data < column_count && !equalsIgnoreCase(axes[first_data], "X")) {
    if (!isFrameOrTimeColumn(axes[first_data]))
      failCell(source, axes_line.number, axes[first_data],
               "column " + std::to_string(first_data + 1) + ": expected Sub Frame or the first X");
    ++first_data;
  }
  if (first_data == column_count || (column_count - first_data) % 3 != 0)
    failLine(source, axes_line.number,
             "expected X, Y, Z column triplets after the frame columns, got " +
                 std::to_string(column_count - first_data) + " columns");

  MarkerRecording recording;
  recording.source = source;
  recording.rate_hz = file_rate;
  std::vector<MarkerColumns> markers;
  std::vector<std::string> column_names(column_count);
  column_names[0] = "Frame";
  for (std::size_t c = 1; c < first_data; ++c) column_names[c] = std::string(axes[c]);
  const auto cellOf = [](const std::vector<std::string_view>& row, std::size_t c) {
    return c < row.size() ? row[c] : std::string_view{};
  };
  std::set<std::string, std::less<>> seen;
  for (std::size_t c = first_data; c < column_count; c += 3) {
    for (int k = 0; k < 3; ++k)
      if (!equalsIgnoreCase(axes[c + k], kAxisNames[k]))
        failLine(source, axes_line.number,
                 "column " + std::to_string(c + k + 1) + ": expected " + std::string(kAxisNames[k]) +
                     " (columns come in X, Y, Z triplets), got " + inQuotes(axes[c + k]));
    const std::string_view full = cellOf(names, c);
    if (full.empty())
      failLine(
          source, names_line.number,
          "column " + std::to_string(c + 1) + ": expected a marker name above its X, Y, Z columns, got an empty cell");
    for (int k = 1; k <= 2; ++k)
      if (!cellOf(names, c + k).empty())
        failLine(source, names_line.number,
                 "column " + std::to_string(c + k + 1) +
                     ": expected an empty cell (one name per X, Y, Z triplet), got " + inQuotes(cellOf(names, c + k)));
    if (!seen.insert(std::string(full)).second)
      failLine(source, names_line.number, "marker " + inQuotes(full) + " appears twice");
    MarkerColumns marker{};
    for (int k = 0; k < 3; ++k) {
      column_names[c + k] = std::string(full) + " " + std::string(kAxisNames[k]);
      const std::string_view unit = cellOf(units, c + k);
      const auto scale = unitScale(unit);
      if (!scale)
        failCell(source, units_line.number, column_names[c + k],
                 "unknown unit " + inQuotes(unit) + ", expected \"mm\", \"cm\" or \"m\"");
      marker.column[k] = static_cast<int>(c + k);
      marker.scale[k] = *scale;
      if (markers.empty() && k == 0) details.file_length_unit = std::string(unit);
    }
    markers.push_back(marker);
    const auto colon = full.rfind(':');
    details.full_names.emplace_back(full);
    details.subjects.emplace_back(colon == std::string_view::npos ? std::string_view{} : full.substr(0, colon));
    recording.marker_names.emplace_back(colon == std::string_view::npos ? full : full.substr(colon + 1));
  }
  // Stripping the subjects must not make two markers the same.
  if (std::set<std::string>(recording.marker_names.begin(), recording.marker_names.end()).size() !=
      recording.marker_names.size())
    recording.marker_names = details.full_names;

  std::vector<std::string_view> cells;
  std::int64_t first_frame = 0;
  std::int64_t frames = 0;
  while (lines.next(line)) {
    if (isBlank(line.text)) break;  // end of the section
    splitCells(line.text, cells);
    checkRowSize(cells, column_count, source, line.number, axes_line.number);
    std::int64_t frame = 0;
    const std::string_view f = cells[0];
    const auto [stop, ec] = std::from_chars(f.data(), f.data() + f.size(), frame);
    if (f.empty() || ec != std::errc() || stop != f.data() + f.size())
      failCell(source, line.number, "Frame", "expected a frame number, got " + inQuotes(f));
    if (frames == 0) {
      first_frame = frame;
    } else if (frame != first_frame + frames) {
      failCell(source, line.number, "Frame",
               "expected frame " + std::to_string(first_frame + frames) + ", got " + std::to_string(frame) +
                   " (frames must be consecutive)");
    }
    ++frames;
    details.missing_samples +=
        readFrame(cells, markers, column_names, source, line.number, recording.positions, recording.valid);
  }
  if (frames == 0) failLine(source, units_line.number, "the Trajectories section has no data rows after its units row");
  recording.first_frame = first_frame - 1;  // Vicon frame numbers are one-based
  details.layout = MarkerCsvLayout::kVicon;
  return recording;
}

}  // namespace

MarkerCsvLayout detectMarkerCsvLayout(std::string_view text) {
  LineReader lines(withoutBom(text));
  Line line;
  while (lines.next(line))
    if (!isBlank(line.text))
      return viconSectionName(line.text).empty() ? MarkerCsvLayout::kPlain : MarkerCsvLayout::kVicon;
  return MarkerCsvLayout::kPlain;
}

MarkerRecording parseMarkerCsv(std::string_view text, const std::string& source_name, const MarkerCsvOptions& options,
                               MarkerCsvDetails* details) {
  const auto scale = unitScale(options.length_unit);
  if (!scale)
    throw InputError(source_name + ": unknown length unit " + inQuotes(options.length_unit) +
                     " (MarkerCsvOptions::length_unit); accepted: \"mm\", \"cm\", \"m\"");
  if (!(options.rate_hz >= 0.0 && options.rate_hz <= kMaxMarkerRateHz))
    throw InputError(source_name + ": rate " + formatNumber(options.rate_hz) + " Hz must be a positive number up to " +
                     formatNumber(kMaxMarkerRateHz) + " Hz, or 0 where the file states it");
  text = withoutBom(text);
  MarkerCsvDetails local;
  MarkerCsvDetails& d = details ? *details : local;
  d = MarkerCsvDetails{};
  if (detectMarkerCsvLayout(text) == MarkerCsvLayout::kVicon) return parseVicon(text, source_name, options, d);
  return parsePlain(text, source_name, options, *scale, d);
}

MarkerRecording readMarkerCsv(const std::filesystem::path& path, const MarkerCsvOptions& options,
                              MarkerCsvDetails* details) {
  const std::string text = readInputFile(path, "marker CSV file", kMaxRecordingFileBytes);
  return parseMarkerCsv(text, path.string(), options, details);
}

}  // namespace stewart
