#include "engine/project/json_reader.hpp"

#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

namespace stewart::project_detail {

namespace {

// RFC 6901 escaping of one reference token.
std::string escapePointerToken(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string unitSuffix(const std::string& unit) {
  return unit.empty() ? "" : " (" + unit + ")";
}

const char* typeName(const json& v) {
  return v.type_name();
}

[[maybe_unused]] bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

Location Location::child(std::string_view key) const {
  return {source, pointer + "/" + escapePointerToken(key)};
}

Location Location::child(std::size_t index) const {
  return {source, pointer + "/" + std::to_string(index)};
}

void fail(const Location& at, const std::string& what, const json& got, const std::string& expected) {
  throw InputError(at.source + ": " + at.where() + ": " + what + ": got " + describeValue(got) + ", expected " +
                   expected);
}

void failWithout(const Location& at, const std::string& what, const std::string& expected) {
  throw InputError(at.source + ": " + at.where() + ": " + what + ", expected " + expected);
}

namespace {

// Appends the compact JSON text of `value` to `out`, stopping once `out` is
// longer than `limit`: dumping a whole huge array (or a deep one: dump
// recurses per level) for an 80-character message would cost its whole size.
// Recursion stays within `limit` levels, as each level adds a character.
void appendBounded(const json& value, std::string& out, std::size_t limit) {
  if (value.is_string()) {
    const std::string& text = value.get_ref<const std::string&>();
    // A cut multi-byte character is shown as U+FFFD rather than thrown on.
    out += json(text.substr(0, limit)).dump(-1, ' ', false, json::error_handler_t::replace);
    return;
  }
  if (!value.is_structured()) {
    out += value.dump();
    return;
  }
  out += value.is_array() ? '[' : '{';
  bool first = true;
  for (auto it = value.begin(); it != value.end() && out.size() <= limit; ++it, first = false) {
    if (!first) out += ',';
    if (value.is_object()) out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ':';
    appendBounded(*it, out, limit);
  }
  out += value.is_array() ? ']' : '}';
}

}  // namespace

std::string describeValue(const json& value) {
  constexpr std::size_t kMaxLength = 80;
  std::string text;
  appendBounded(value, text, kMaxLength);
  if (text.size() > kMaxLength) text = text.substr(0, kMaxLength - 3) + "...";
  return text;
}

std::string formatNumber(double value) {
  // 12 significant digits hide the rounding of degree <-> radian conversions.
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", value);
  return text;
}

bool NumberRule::accepts(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lower_open ? v > lower : v >= lower;
  const bool below = upper_open ? v < upper : v <= upper;
  return above && below;
}

std::string NumberRule::describe() const {
  const bool has_lower = std::isfinite(lower), has_upper = std::isfinite(upper);
  std::string text;
  if (has_lower && has_upper) {
    text = "a number in " + std::string(lower_open ? "(" : "[") + formatNumber(lower) + ", " + formatNumber(upper) +
           (upper_open ? ")" : "]");
  } else if (has_lower) {
    text = "a number " + std::string(lower_open ? "> " : ">= ") + formatNumber(lower);
  } else if (has_upper) {
    text = "a number " + std::string(upper_open ? "< " : "<= ") + formatNumber(upper);
  } else {
    text = "a number";
  }
  return text + unitSuffix(unit);
}

NumberRule anyNumber(std::string unit) {
  return {.unit = std::move(unit)};
}
NumberRule positive(std::string unit) {
  return {.lower = 0.0, .lower_open = true, .unit = std::move(unit)};
}
NumberRule nonNegative(std::string unit) {
  return {.lower = 0.0, .unit = std::move(unit)};
}
NumberRule greaterThan(double bound, std::string unit) {
  return {.lower = bound, .lower_open = true, .unit = std::move(unit)};
}
NumberRule closedRange(double lo, double hi, std::string unit) {
  return {.lower = lo, .upper = hi, .unit = std::move(unit)};
}
NumberRule halfOpenRange(double lo_open, double hi_closed, std::string unit) {
  return {.lower = lo_open, .upper = hi_closed, .lower_open = true, .unit = std::move(unit)};
}

double readNumber(const json& v, const Location& at, const NumberRule& rule) {
  if (!v.is_number()) fail(at, "wrong type (" + std::string(typeName(v)) + ")", v, rule.describe());
  const double x = v.get<double>();
  if (!rule.accepts(x)) fail(at, "out of range", v, rule.describe());
  return x;
}

int readInteger(const json& v, const Location& at, int lo, int hi) {
  const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer()) fail(at, "wrong type (" + std::string(typeName(v)) + ")", v, expected);
  const auto x = v.get<std::int64_t>();
  if (x < lo || x > hi) fail(at, "out of range", v, expected);
  return static_cast<int>(x);
}

std::string readString(const json& v, const Location& at) {
  if (!v.is_string()) fail(at, "wrong type (" + std::string(typeName(v)) + ")", v, "a string");
  return v.get<std::string>();
}

Vec3 readVec3(const json& v, const Location& at, const NumberRule& rule) {
  const std::string expected = "an array of 3 numbers" + unitSuffix(rule.unit);
  if (!v.is_array() || v.size() != 3) fail(at, "wrong type or size", v, expected);
  Vec3 out;
  for (std::size_t i = 0; i < 3; ++i) out[static_cast<int>(i)] = readNumber(v[i], at.child(i), rule);
  return out;
}

const json& requireArray(const json& v, const Location& at, std::size_t min_size, std::size_t max_size,
                         const std::string& element_description) {
  std::string expected = "an array of ";
  if (min_size == max_size)
    expected += std::to_string(min_size);
  else if (max_size == std::numeric_limits<std::size_t>::max())
    expected += "at least " + std::to_string(min_size);
  else
    expected += std::to_string(min_size) + " to " + std::to_string(max_size);
  expected += " " + element_description;
  if (!v.is_array()) fail(at, "wrong type (" + std::string(typeName(v)) + ")", v, expected);
  if (v.size() < min_size || v.size() > max_size)
    fail(at, "wrong number of elements (" + std::to_string(v.size()) + ")", v, expected);
  return v;
}

ObjectReader::ObjectReader(const json& value, Location at) : value_(&value), at_(std::move(at)) {
  if (!value.is_object()) fail(at_, "wrong type (" + std::string(typeName(value)) + ")", value, "an object");
  if (const json* note = optional("note")) readString(*note, at_.child("note"));
}

bool ObjectReader::has(std::string_view key) const {
  return value_->contains(key);
}

const json& ObjectReader::required(std::string_view key, const std::string& expected) {
  read_.emplace(key);
  const auto it = value_->find(key);
  if (it == value_->end()) failWithout(at(key), "missing required key", expected);
  return *it;
}

const json* ObjectReader::optional(std::string_view key) {
  read_.emplace(key);
  const auto it = value_->find(key);
  return it == value_->end() ? nullptr : &*it;
}

double ObjectReader::number(std::string_view key, const NumberRule& rule) {
  return readNumber(required(key, rule.describe()), at(key), rule);
}

double ObjectReader::number(std::string_view key, double fallback, const NumberRule& rule) {
  const json* v = optional(key);
  return v ? readNumber(*v, at(key), rule) : fallback;
}

double ObjectReader::angleDeg(std::string_view key, const NumberRule& rule_deg) {
  assert(endsWith(key, "_deg"));
  return number(key, rule_deg) * std::numbers::pi / 180.0;
}

double ObjectReader::angleDeg(std::string_view key, double fallback_deg, const NumberRule& rule_deg) {
  assert(endsWith(key, "_deg"));
  return number(key, fallback_deg, rule_deg) * std::numbers::pi / 180.0;
}

int ObjectReader::integer(std::string_view key, int lo, int hi) {
  return readInteger(required(key, "an integer"), at(key), lo, hi);
}

int ObjectReader::integer(std::string_view key, int fallback, int lo, int hi) {
  const json* v = optional(key);
  return v ? readInteger(*v, at(key), lo, hi) : fallback;
}

bool ObjectReader::boolean(std::string_view key, bool fallback) {
  const json* v = optional(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(at(key), "wrong type (" + std::string(typeName(*v)) + ")", *v, "true or false");
  return v->get<bool>();
}

std::string ObjectReader::string(std::string_view key) {
  return readString(required(key, "a string"), at(key));
}

std::string ObjectReader::string(std::string_view key, const std::string& fallback) {
  const json* v = optional(key);
  return v ? readString(*v, at(key)) : fallback;
}

namespace {
std::string listChoices(std::span<const std::string_view> choices) {
  std::string text = "one of ";
  for (std::size_t i = 0; i < choices.size(); ++i) text += (i ? ", \"" : "\"") + std::string(choices[i]) + "\"";
  return text;
}

std::string checkChoice(const json& v, const Location& at, std::span<const std::string_view> choices) {
  if (!v.is_string()) fail(at, "wrong type (" + std::string(typeName(v)) + ")", v, listChoices(choices));
  const std::string s = v.get<std::string>();
  for (std::string_view c : choices)
    if (s == c) return s;
  fail(at, "unknown value", v, listChoices(choices));
}
}  // namespace

std::string ObjectReader::choice(std::string_view key, std::span<const std::string_view> choices) {
  return checkChoice(required(key, listChoices(choices)), at(key), choices);
}

std::string ObjectReader::choice(std::string_view key, const std::string& fallback,
                                 std::span<const std::string_view> choices) {
  const json* v = optional(key);
  return v ? checkChoice(*v, at(key), choices) : fallback;
}

Vec3 ObjectReader::vec3(std::string_view key, const NumberRule& rule) {
  return readVec3(required(key, "an array of 3 numbers" + unitSuffix(rule.unit)), at(key), rule);
}

Vec3 ObjectReader::vec3(std::string_view key, const Vec3& fallback, const NumberRule& rule) {
  const json* v = optional(key);
  return v ? readVec3(*v, at(key), rule) : fallback;
}

ObjectReader ObjectReader::object(std::string_view key) {
  return {required(key, "an object"), at(key)};
}

std::optional<ObjectReader> ObjectReader::optionalObject(std::string_view key) {
  const json* v = optional(key);
  if (!v) return std::nullopt;
  return ObjectReader(*v, at(key));
}

void ObjectReader::finish() const {
  for (const auto& [key, value] : value_->items()) {
    if (read_.contains(key)) continue;
    std::string known;
    for (const std::string& k : read_) known += (known.empty() ? "" : ", ") + k;
    fail(at(key), "unknown key \"" + key + "\"", value, "one of the keys " + known);
  }
}

std::string readUniqueName(ObjectReader& element, const Location& array_at, std::size_t index,
                           std::map<std::string, std::size_t>& seen, const std::string& what) {
  const std::string name = element.string("name");
  if (name.empty()) fail(element.at("name"), "empty", name, "a non-empty " + what + " name");
  if (const auto [it, inserted] = seen.emplace(name, index); !inserted)
    fail(element.at("name"), "duplicate " + what + " name (also at " + array_at.child(it->second).where() + ")", name,
         "a name unique within the project");
  return name;
}

}  // namespace stewart::project_detail
