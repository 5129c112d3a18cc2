#pragma once
// JSON text -> document, for project files and anything parsed like them.
// Stricter than nlohmann::json::parse, and every failure is an InputError
// naming the source: syntax errors and numbers outside the range of a double
// (1e400) give the line and column; a key repeated in one object and nesting
// deeper than kMaxJsonNesting are refused. The nesting limit is checked while
// parsing, before a deep tree exists: nlohmann's dump, comparison and copy
// recurse once per level, so a 100000-deep document would overflow the stack
// later (in an error message, an undo snapshot, a save).

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace stewart {

// Arrays and objects nested deeper than this are refused. Project files nest
// about six levels.
inline constexpr int kMaxJsonNesting = 256;

// Parses `text`; `source` (a file name) starts every message.
nlohmann::json parseJsonDocument(std::string_view text, const std::string& source);

// The offset of the first '[' or '{' (outside strings) that opens a level
// deeper than `max_depth`, or nullopt. A linear scan, no tree is built.
std::optional<std::size_t> offsetBeyondNesting(std::string_view text, int max_depth);

// 1-based line and column of the byte at 0-based `offset` in `text`.
std::pair<std::size_t, std::size_t> lineAndColumn(std::string_view text, std::size_t offset);

}  // namespace stewart
