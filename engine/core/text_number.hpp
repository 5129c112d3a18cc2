#pragma once
// Parsing one number from a text field, shared by the text-file readers.

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

namespace stewart {

// The finite decimal number that is the whole of `text` (a leading '+' is
// allowed), or nullopt: empty fields, trailing characters, NaN and infinities
// are all rejected, so callers can report the field as bad input.
inline std::optional<double> parseFiniteNumber(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

}  // namespace stewart
