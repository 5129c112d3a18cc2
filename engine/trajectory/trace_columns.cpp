#include "engine/trajectory/trace_columns.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <utility>

#include "engine/core/error.hpp"
#include "engine/core/text_number.hpp"

namespace stewart::trace_text {

namespace {

constexpr std::array<std::pair<const char*, TraceDelimiter>, 5> kDelimiters{
    {{"auto", TraceDelimiter::Auto},
     {"comma", TraceDelimiter::Comma},
     {"semicolon", TraceDelimiter::Semicolon},
     {"tab", TraceDelimiter::Tab},
     {"whitespace", TraceDelimiter::Whitespace}}};

std::string_view trimmedBlanks(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// A row as messages quote it: long lines (a whole file without line breaks) are cut.
std::string quoted(std::string_view line) {
  constexpr std::size_t kLongest = 80;
  if (line.size() <= kLongest) return "\"" + std::string(line) + "\"";
  return "\"" + std::string(line.substr(0, kLongest)) + "...\" (" + std::to_string(line.size()) + " characters)";
}

}  // namespace

TraceDelimiter delimiterFromName(const std::string& name, const std::string& what) {
  for (const auto& [known, delimiter] : kDelimiters)
    if (name == known) return delimiter;
  std::string accepted;
  for (const auto& entry : kDelimiters)
    accepted += (accepted.empty() ? "\"" : ", \"") + std::string(entry.first) + "\"";
  throw InputError(what + ": unknown delimiter \"" + name + "\", expected one of " + accepted);
}

const char* delimiterName(TraceDelimiter delimiter) {
  for (const auto& [name, known] : kDelimiters)
    if (known == delimiter) return name;
  return "?";
}

void checkColumns(const TraceColumns& columns, std::span<const std::string> value_names, const std::string& what) {
  if (columns.values.size() != value_names.size())
    throw InputError(what + ": got " + std::to_string(columns.values.size()) + " value columns, expected " +
                     std::to_string(value_names.size()));
  if (columns.time < 1)
    throw InputError(what + ": time column " + std::to_string(columns.time) +
                     ", expected a column number from 1 (the first field of a row)");
  for (std::size_t i = 0; i < columns.values.size(); ++i) {
    const int c = columns.values[i];
    const std::string named = "column " + std::to_string(c) + " (" + value_names[i] + ")";
    if (c < 1) throw InputError(what + ": " + named + ", expected a column number from 1 (the first field of a row)");
    if (c == columns.time)
      throw InputError(what + ": " + named + " is also the time column, expected a column other than " +
                       std::to_string(columns.time));
    for (std::size_t j = 0; j < i; ++j)
      if (columns.values[j] == c)
        throw InputError(what + ": " + named + " is chosen twice (also for " + value_names[j] +
                         "), expected a different column for each value");
  }
  if (columns.row_width < 0)
    throw InputError(what + ": row width " + std::to_string(columns.row_width) + ", expected 0 (any) or more");
  if (columns.header_rows && *columns.header_rows < 0)
    throw InputError(what + ": header rows " + std::to_string(*columns.header_rows) + ", expected 0 or more");
}

bool inHeaderRows(const TraceColumns& columns, int line_number) {
  return columns.header_rows && line_number <= *columns.header_rows;
}

std::vector<std::string> splitFields(std::string_view line, TraceDelimiter delimiter) {
  const char* separators = delimiter == TraceDelimiter::Comma       ? ","
                           : delimiter == TraceDelimiter::Semicolon ? ";"
                           : delimiter == TraceDelimiter::Tab       ? "\t"
                                                                    : " \t";
  const bool keep_empty = delimiter != TraceDelimiter::Whitespace;
  std::vector<std::string> fields;
  std::size_t pos = 0;
  while (true) {
    const auto end = line.find_first_of(separators, pos);
    const std::string_view field = trimmedBlanks(line.substr(pos, end == std::string_view::npos ? end : end - pos));
    if (keep_empty || !field.empty()) fields.emplace_back(field);
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  if (delimiter != TraceDelimiter::Comma)
    for (std::string& f : fields) std::replace(f.begin(), f.end(), ',', '.');
  return fields;
}

bool holdsNumber(std::span<const std::string> fields, int column) {
  return column >= 1 && static_cast<std::size_t>(column) <= fields.size() &&
         parseFiniteNumber(fields[static_cast<std::size_t>(column) - 1]).has_value();
}

std::vector<double> numbersInColumns(std::span<const std::string> fields, std::span<const int> columns,
                                     std::span<const std::string> names, const std::string& at, std::string_view line) {
  std::vector<std::size_t> left_to_right(columns.size());
  std::iota(left_to_right.begin(), left_to_right.end(), 0);
  std::sort(left_to_right.begin(), left_to_right.end(),
            [&](std::size_t a, std::size_t b) { return columns[a] < columns[b]; });
  std::vector<double> numbers(columns.size());
  for (const std::size_t i : left_to_right) {
    const int column = columns[i];
    const std::string named = at + "column " + std::to_string(column) + " (" + names[i] + "): ";
    if (column < 1 || static_cast<std::size_t>(column) > fields.size())
      throw InputError(named + "out of range: got " + std::to_string(fields.size()) + " field" +
                       (fields.size() == 1 ? "" : "s") + " in " + quoted(line) + ", expected at least " +
                       std::to_string(column));
    const std::string& cell = fields[static_cast<std::size_t>(column) - 1];
    const auto value = parseFiniteNumber(cell);
    if (!value) throw InputError(named + "not a number: got \"" + cell + "\", expected a finite decimal number");
    numbers[i] = *value;
  }
  return numbers;
}

}  // namespace stewart::trace_text
