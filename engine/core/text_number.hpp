#pragma once
// Parsing one number from a text field, shared by the text-file readers and
// the command line, and the short form numbers take in messages.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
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

// A number as messages show it: up to 6 significant digits ("1e+06", "0.001", "120").
inline std::string numberText(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace stewart
