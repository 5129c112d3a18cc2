#include "engine/plot/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

namespace stewart {

namespace {

constexpr int kMaxTicks = 1000;

// Ticks of spacing `step` covering [lo, hi]: indices floor(lo/step)..ceil(hi/step).
std::pair<double, double> tickIndexRange(double lo, double hi, double step) {
  // A small tolerance so that 1.0000000000000002 / 0.2 does not add a tick.
  const double eps = 1e-9;
  return {std::floor(lo / step + eps), std::ceil(hi / step - eps)};
}

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

// Widens a degenerate extent, pads it and extends it to ticks.
std::pair<double, double> niceRange(Extent e, double pad_fraction) {
  if (!e.valid()) return {0.0, 1.0};
  double lo = e.lo, hi = e.hi;
  if (!(hi - lo > 1e-12 * std::max(std::abs(lo), std::abs(hi))) || hi - lo <= 0.0) {
    const double mid = 0.5 * (lo + hi);
    const double half = mid != 0.0 ? 0.1 * std::abs(mid) : 1.0;
    lo = mid - half;
    hi = mid + half;
  } else {
    const double pad = pad_fraction * (hi - lo);
    lo -= pad;
    hi += pad;
  }
  const std::vector<double> ticks = niceTicks(lo, hi);
  if (ticks.size() >= 2) return {ticks.front(), ticks.back()};
  return {lo, hi};
}

}  // namespace

Rgba seriesColour(int index) {
  // Tableau-like palette: dark enough on white, distinct in hue.
  static constexpr Rgba kPalette[8] = {
      {0.122f, 0.467f, 0.706f, 1.0f},  // blue
      {1.000f, 0.498f, 0.055f, 1.0f},  // orange
      {0.173f, 0.627f, 0.173f, 1.0f},  // green
      {0.839f, 0.153f, 0.157f, 1.0f},  // red
      {0.580f, 0.404f, 0.741f, 1.0f},  // purple
      {0.549f, 0.337f, 0.294f, 1.0f},  // brown
      {0.890f, 0.467f, 0.761f, 1.0f},  // pink
      {0.090f, 0.745f, 0.812f, 1.0f},  // cyan
  };
  const int i = ((index % 8) + 8) % 8;
  return kPalette[i];
}

std::vector<double> niceTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (!(lo < hi)) return {lo};
  target_count = std::clamp(target_count, 2, 100);
  const double range = hi - lo;
  if (!std::isfinite(range)) return {lo, hi};
  // Try the 1-2-5 steps around range / (target - 1); keep the count nearest
  // to the target (the finer step on a tie).
  const double raw = range / (target_count - 1);
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  double best_step = 0.0;
  double best_score = std::numeric_limits<double>::infinity();
  for (int k = -1; k <= 1; ++k) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double step = m * base * std::pow(10.0, k);
      if (!(step > 0.0) || !std::isfinite(step)) continue;
      const auto [first, last] = tickIndexRange(lo, hi, step);
      const double count = last - first + 1;
      const double score = std::abs(count - target_count);
      if (score < best_score) {
        best_score = score;
        best_step = step;
      }
    }
  }
  if (best_step <= 0.0) return {lo, hi};
  const auto [first, last] = tickIndexRange(lo, hi, best_step);
  // A step below the resolution of lo (e.g. 1e6 +- 1e-12) cannot make ticks.
  if (last - first + 1 > kMaxTicks || first * best_step == (first + 1) * best_step) return {lo, hi};
  std::vector<double> ticks;
  for (double i = first; i <= last; i += 1.0) {
    double v = i * best_step;
    if (std::abs(v) < best_step * 1e-9) v = 0.0;  // no -0 or 1e-17
    ticks.push_back(v);
  }
  return ticks;
}

std::array<double, 4> chartRanges(const Chart& chart) {
  Extent xs, ys;
  for (const ChartSeries& s : chart.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xs.add(s.x[i]);
      ys.add(s.y[i]);
    }
  }
  for (const ChartLimit& l : chart.limits) ys.add(l.y);
  std::array<double, 4> r{};
  if (chart.x_min < chart.x_max) {
    r[0] = chart.x_min;
    r[1] = chart.x_max;
  } else {
    std::tie(r[0], r[1]) = niceRange(xs, 0.0);
  }
  if (chart.y_min < chart.y_max) {
    r[2] = chart.y_min;
    r[3] = chart.y_max;
  } else {
    std::tie(r[2], r[3]) = niceRange(ys, 0.05);
  }
  return r;
}

std::string formatTick(double value, double step, double magnitude) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  if (!(step > 0.0) || !std::isfinite(step)) step = std::abs(value) > 0 ? std::abs(value) : 1.0;
  if (std::abs(value) < step * 1e-9) value = 0.0;
  if (magnitude <= 0.0) magnitude = std::abs(value);
  char buffer[64];
  const bool scientific = magnitude >= 1e6 || (magnitude > 0.0 && magnitude < 1e-3);
  if (scientific && value != 0.0) {
    // Digits after the mantissa's point: enough to tell ticks `step` apart.
    const int digits = std::clamp(
        static_cast<int>(std::floor(std::log10(std::abs(value))) - std::floor(std::log10(step) + 1e-9)), 0, 12);
    std::snprintf(buffer, sizeof buffer, "%.*e", digits, value);
    std::string s(buffer);
    const std::size_t e = s.find('e');
    std::string mantissa = s.substr(0, e);
    if (mantissa.find('.') != std::string::npos) {
      while (mantissa.back() == '0') mantissa.pop_back();
      if (mantissa.back() == '.') mantissa.pop_back();
    }
    const int exponent = std::atoi(s.c_str() + e + 1);
    return mantissa + "e" + std::to_string(exponent);
  }
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 15);
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string s(buffer);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

}  // namespace stewart
