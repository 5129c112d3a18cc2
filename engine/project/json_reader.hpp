#pragma once
// Path-tracking validation of JSON input (internal to engine/project). Every
// value is read through a reader that knows its JSON pointer, so each check is
// one line and each failure is an InputError of the form
//   <file>: <json pointer>: <what is wrong>: got <value>, expected <expectation>
// ObjectReader records the keys it was asked for; finish() rejects the rest.

#include <cstddef>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/pose.hpp"

namespace stewart::project_detail {

using nlohmann::json;

// Where a value sits: the file (or other source name) and its JSON pointer.
struct Location {
  std::string source;
  std::string pointer;  // "" for the document root

  Location child(std::string_view key) const;
  Location child(std::size_t index) const;
  std::string where() const { return pointer.empty() ? "/" : pointer; }
  // "<source>: <pointer>", the start of a message about the value here.
  std::string place() const { return source + ": " + where(); }
};

// Throws InputError "<source>: <pointer>: <what>: got <got>, expected <expected>".
[[noreturn]] void fail(const Location& at, const std::string& what, const json& got, const std::string& expected);
// The same without a value (missing keys, structural problems).
[[noreturn]] void failWithout(const Location& at, const std::string& what, const std::string& expected);

// A JSON value as it appears in messages (compact, truncated).
std::string describeValue(const json& value);
// A number as it appears in messages (12 significant digits).
std::string formatNumber(double value);

// Accepted range of a number and the unit named in messages.
struct NumberRule {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;
  std::string unit;  // e.g. "m", "deg", "kg m^2"; empty for pure numbers

  bool accepts(double v) const;
  std::string describe() const;  // "a number > 0 (m)"
};
NumberRule anyNumber(std::string unit = "");
NumberRule positive(std::string unit = "");
NumberRule nonNegative(std::string unit = "");
NumberRule greaterThan(double bound, std::string unit = "");
NumberRule closedRange(double lo, double hi, std::string unit = "");
NumberRule halfOpenRange(double lo_open, double hi_closed, std::string unit = "");  // (lo, hi]

// Readers of single values at a location.
double readNumber(const json& v, const Location& at, const NumberRule& rule);
int readInteger(const json& v, const Location& at, int lo, int hi);
std::string readString(const json& v, const Location& at);
Vec3 readVec3(const json& v, const Location& at, const NumberRule& rule);
const json& requireArray(const json& v, const Location& at, std::size_t min_size, std::size_t max_size,
                         const std::string& element_description);

class ObjectReader {
 public:
  // Throws unless `value` is an object. A "note" string is accepted in every object.
  ObjectReader(const json& value, Location at);

  const Location& location() const { return at_; }
  Location at(std::string_view key) const { return at_.child(key); }
  bool has(std::string_view key) const;
  // The raw value of a required key (marked as read).
  const json& required(std::string_view key, const std::string& expected);
  // The raw value of an optional key, or nullptr (marked as read either way).
  const json* optional(std::string_view key);

  double number(std::string_view key, const NumberRule& rule);
  double number(std::string_view key, double fallback, const NumberRule& rule);
  // An angle given in degrees, returned in radians; the key must end in "_deg".
  double angleDeg(std::string_view key, const NumberRule& rule_deg);
  double angleDeg(std::string_view key, double fallback_deg, const NumberRule& rule_deg);
  int integer(std::string_view key, int lo, int hi);
  int integer(std::string_view key, int fallback, int lo, int hi);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::string string(std::string_view key, const std::string& fallback);
  // One of `choices`; the message lists them.
  std::string choice(std::string_view key, std::span<const std::string_view> choices);
  std::string choice(std::string_view key, const std::string& fallback, std::span<const std::string_view> choices);
  Vec3 vec3(std::string_view key, const NumberRule& rule);
  Vec3 vec3(std::string_view key, const Vec3& fallback, const NumberRule& rule);
  ObjectReader object(std::string_view key);
  std::optional<ObjectReader> optionalObject(std::string_view key);

  // Rejects keys that were never asked for, naming the first one and listing the known ones.
  void finish() const;

 private:
  const json* value_;
  Location at_;
  std::set<std::string, std::less<>> read_;
};

// "one of \"a\", \"b\"" for the keys of a registry map, for messages.
template <class Map>
std::string oneOfKeys(const Map& map) {
  std::string text = "one of ";
  bool first = true;
  for (const auto& entry : map) {
    text += (first ? "\"" : ", \"") + entry.first + "\"";
    first = false;
  }
  return text;
}

// The "name" of element `index` of the array at `array_at`: non-empty and
// not used by an earlier element (`seen` maps names to their indices).
// `what` names the kind of element in messages ("job", "trajectory").
std::string readUniqueName(ObjectReader& element, const Location& array_at, std::size_t index,
                           std::map<std::string, std::size_t>& seen, const std::string& what);

}  // namespace stewart::project_detail
