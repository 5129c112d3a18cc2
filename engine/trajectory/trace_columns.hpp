#pragma once
// Which fields of a numeric text table the trace readers take (surrogate.hpp,
// pose_trace.hpp): the time column, the value columns, how a line is split and
// how many lines of header precede the data. Real recordings come as exports
// with more columns than the reader needs, in any order, with or without a
// header, so the layout is declared rather than guessed.
//
// Columns are numbered from 1, as a spreadsheet user counts them: column 3 is
// the third field of a row.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace stewart {

enum class TraceDelimiter {
  Auto,       // the reader's own rule, decided per line (see its header)
  Comma,      // ',' separates; '.' is the decimal point
  Semicolon,  // ';' separates; a ',' in a field is a decimal comma
  Tab,        // a tab separates; a ',' in a field is a decimal comma
  Whitespace  // runs of spaces and tabs separate; a ',' in a field is a decimal comma
};

struct TraceColumns {
  int time = 1;             // 1-based column of t
  std::vector<int> values;  // 1-based columns of the values, in the order the reader takes them
  // > 0: every data row has exactly this many fields (the readers' classic
  // layouts, which name no columns); 0: a row may have any number of fields
  // as long as it holds the chosen columns.
  int row_width = 0;
  // nullopt: the first non-blank, non-comment line is a header when its time
  // cell is missing or not a number; N: the first N lines of the file are
  // skipped whatever they hold, and every later line is data (or a comment).
  std::optional<int> header_rows;
  TraceDelimiter delimiter = TraceDelimiter::Auto;
};

namespace trace_text {

// "auto", "comma", "semicolon", "tab", "whitespace" (the project file's names) and back.
TraceDelimiter delimiterFromName(const std::string& name, const std::string& what = "delimiter");
const char* delimiterName(TraceDelimiter delimiter);

// Throws InputError naming `what` unless every column is >= 1, no column is
// chosen twice and none is the time column; `value_names` name the value
// columns in the message (one name per entry of columns.values).
void checkColumns(const TraceColumns& columns, std::span<const std::string> value_names, const std::string& what);

// Whether 1-based `line_number` is one of the declared header rows.
bool inHeaderRows(const TraceColumns& columns, int line_number);

// The fields of `line` split on an explicit delimiter (not Auto), trimmed of
// blanks; empty fields are kept (except between whitespace), so "1;;2" has
// three fields and the empty one is reported rather than shifting the row.
// Decimal commas become points except for TraceDelimiter::Comma.
std::vector<std::string> splitFields(std::string_view line, TraceDelimiter delimiter);

// Whether the cell of 1-based `column` exists and is a finite number.
bool holdsNumber(std::span<const std::string> fields, int column);

// The numbers of the 1-based `columns` of one row, in the order given. Cells
// are checked from left to right, so the first bad cell of the row is named:
//   "<at>column 9 (x): out of range: got 7 fields in \"...\", expected at least 9"
//   "<at>column 4 (z): not a number: got \"abc\", expected a finite decimal number"
// `names[i]` names columns[i]; `at` is trace_text::where(); `line` is the row.
std::vector<double> numbersInColumns(std::span<const std::string> fields, std::span<const int> columns,
                                     std::span<const std::string> names, const std::string& at, std::string_view line);

}  // namespace trace_text

}  // namespace stewart
