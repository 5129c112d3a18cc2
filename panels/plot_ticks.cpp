#include "panels/plot_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace stewart::panels {
namespace {

// A step of mantissa x 10^exponent with mantissa in {1, 2, 5}; kept apart so tick values are computed as
// integer multiples scaled once, which gives 0.6 rather than 3 x 0.2 = 0.6000000000000001.
struct NiceStep {
  int mantissa = 1;
  int exponent = 0;
};

double pow10(int e) {
  return std::pow(10.0, e);
}

double tickValue(long long k, const NiceStep& s) {
  const double units = static_cast<double>(k) * s.mantissa;
  return s.exponent >= 0 ? units * pow10(s.exponent) : units / pow10(-s.exponent);
}

double stepValue(const NiceStep& s) {
  return tickValue(1, s);
}

NiceStep niceStep(double raw) {
  int e = static_cast<int>(std::floor(std::log10(raw)));
  double m = raw / pow10(e);
  if (m < 1) m *= 10, --e;  // log10 rounding at exact powers of ten
  if (m >= 10) m /= 10, ++e;
  // Thresholds at the geometric midpoints, so the chosen step is the nearest nice one in log scale.
  NiceStep s;
  s.exponent = e;
  if (m < std::sqrt(2.0)) {
    s.mantissa = 1;
  } else if (m < std::sqrt(10.0)) {
    s.mantissa = 2;
  } else if (m < std::sqrt(50.0)) {
    s.mantissa = 5;
  } else {
    s.mantissa = 1;
    s.exponent = e + 1;
  }
  return s;
}

// True for a written zero ("0", "0.00", "0e0"), whose minus sign is dropped; false for "inf" and "nan".
bool isWrittenZero(const char* text) {
  bool zero_seen = false;
  for (const char* c = text; *c != '\0' && *c != 'e'; ++c) {
    if (*c == '0') {
      zero_seen = true;
    } else if (*c != '.') {
      return false;
    }
  }
  return zero_seen;
}

// Rewrites printf's "e+06" / "e-05" exponent into the shorter "e6" / "e-5".
std::string compactExponent(const std::string& text) {
  const auto pos = text.find('e');
  if (pos == std::string::npos) return text;
  std::string out = text.substr(0, pos + 1);
  std::size_t i = pos + 1;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    if (text[i] == '-') out += '-';
    ++i;
  }
  while (i + 1 < text.size() && text[i] == '0') ++i;
  out += text.substr(i);
  return out;
}

std::string printed(const char* format, int precision, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, precision, value);
  const char* text = buffer;
  if (text[0] == '-' && isWrittenZero(text + 1)) ++text;
  return text;
}

// Smallest number of decimals, at least `minimum`, that writes `step` exactly (0.25 needs 2, not 1).
int decimalsFor(double step, int minimum) {
  int decimals = std::max(0, minimum);
  for (int extra = 0; extra < 3; ++extra, ++decimals) {
    const double scaled = step * pow10(decimals);
    if (std::abs(scaled - std::round(scaled)) <= 1e-6 * std::max(1.0, std::abs(scaled))) break;
  }
  return decimals;
}

}  // namespace

Ticks niceTicks(double lo, double hi, int target_count) {
  Ticks ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  if (lo > hi) std::swap(lo, hi);
  const int target = std::clamp(target_count, 1, 1000);
  const double span = hi - lo;
  if (!std::isfinite(span)) return ticks;
  if (span == 0) {
    // One tick; the step matches the +-10 % span a flat plot gets, so the label has sensible decimals.
    const double flat_span = lo != 0 ? std::abs(lo) * 0.2 : 2.0;
    ticks.step = stepValue(niceStep(flat_span / target));
    ticks.values.push_back(lo);
    return ticks;
  }
  const NiceStep nice = niceStep(span / target);
  ticks.step = stepValue(nice);
  if (!(ticks.step > 0) || !std::isfinite(ticks.step)) return ticks;

  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (magnitude / ticks.step > 1e15) {
    // The span is below double resolution at this magnitude: distinct ticks cannot be written.
    ticks.values = {lo, hi};
    return ticks;
  }
  const double slack = 1e-9;  // bounds that are multiples of the step up to rounding still get their tick
  const auto first = static_cast<long long>(std::ceil(lo / ticks.step - slack));
  const auto last = static_cast<long long>(std::floor(hi / ticks.step + slack));
  for (long long k = first; k <= last; ++k) {
    ticks.values.push_back(std::clamp(tickValue(k, nice), lo, hi));
  }
  return ticks;
}

std::string formatTick(double value, double step) {
  if (!std::isfinite(value) || !(step > 0) || !std::isfinite(step)) return printed("%.*g", 6, value);
  if (std::abs(value) < step * 1e-6) value = 0;  // 1e-17 from summing steps is zero
  if (std::abs(value) >= 1e6 || step < 1e-4) {
    if (value == 0) return "0";
    const int value_exponent = static_cast<int>(std::floor(std::log10(std::abs(value))));
    const int step_exponent = static_cast<int>(std::floor(std::log10(step) + 1e-9));
    const int mantissa_decimals = std::clamp(value_exponent - step_exponent, 0, 15);
    const double step_in_mantissa = step / pow10(value_exponent);
    return compactExponent(printed("%.*e", decimalsFor(step_in_mantissa, mantissa_decimals), value));
  }
  const int decimals = decimalsFor(step, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  return printed("%.*f", decimals, value);
}

std::string formatValue(double value, const std::string& unit) {
  std::string text;
  if (std::isnan(value)) return "-";
  if (!std::isfinite(value) || value == 0) {
    text = value == 0 ? "0" : (value > 0 ? "inf" : "-inf");
  } else {
    // The exponent after rounding to 4 significant digits (9.9996 -> 1.000e+01) picks the notation.
    const std::string scientific = printed("%.*e", 3, value);
    const int exponent = std::atoi(scientific.c_str() + scientific.find('e') + 1);
    if (exponent >= -4 && exponent < 6) {
      text = printed("%.*f", std::max(0, 3 - exponent), value);
    } else {
      text = compactExponent(scientific);
    }
  }
  if (!unit.empty()) text += " " + unit;
  return text;
}

}  // namespace stewart::panels
