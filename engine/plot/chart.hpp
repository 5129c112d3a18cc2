#pragma once
// Backend-neutral time-series charts: what a plot shows (series, limits,
// labels, units), filled by the engine (e.g. from a trajectory's actuator
// values) and drawn by app/render's chart renderer into images, the same way
// scenes are. No GL here.

#include <array>
#include <string>
#include <vector>

#include "engine/scene/scene.hpp"

namespace stewart {

struct ChartSeries {
  std::string name;       // legend text, e.g. "leg 1"
  std::vector<double> x;  // usually time [s]; same length as y, increasing
  std::vector<double> y;  // in the chart's y unit
  Rgba colour;
  float width_px = 1.5f;
  bool dashed = false;
};

// A horizontal line across the plot area, e.g. an actuator limit.
struct ChartLimit {
  std::string name;  // legend text, e.g. "stroke max"
  double y = 0.0;
  Rgba colour{0.8f, 0.1f, 0.1f, 1.0f};
  bool dashed = true;
};

struct Chart {
  std::string title;
  std::string x_label = "time";
  std::string x_unit = "s";
  std::string y_label;
  std::string y_unit;
  std::vector<ChartSeries> series;
  std::vector<ChartLimit> limits;
  // Axis ranges; when min >= max the range is taken from the data (and, for
  // y, the limits), padded by 5 % and extended to "nice" tick values. The x
  // (time) range is not padded, only extended to ticks, so that a recording
  // starting at 0 s starts the axis at 0 s. Non-finite samples are ignored.
  double x_min = 0.0, x_max = 0.0;
  double y_min = 0.0, y_max = 0.0;
  bool legend = true;
};

// Distinct colours for up to 8 series (then they repeat), readable on white.
Rgba seriesColour(int index);

// Tick positions for [lo, hi]: about `target_count` values, a step of 1, 2 or
// 5 times a power of ten, covering the range (first <= lo, last >= hi). lo < hi;
// otherwise (or for non-finite input) the result holds lo only, or is empty.
std::vector<double> niceTicks(double lo, double hi, int target_count = 6);

// The axis ranges the chart will show: the given ones, or from the data as
// described at Chart::x_min. Returns {x_min, x_max, y_min, y_max}; a flat
// series gets a range of +-1 (or +-10 % of its value) around it.
std::array<double, 4> chartRanges(const Chart& chart);

// A compact tick label for `value` on an axis with tick spacing `step`: as
// few decimals as the step needs, no trailing zeros ("0.2", "-5", "12.5"),
// scientific ("1.5e6", "2e-5") only when the ticks' magnitude is >= 1e6 or
// < 1e-3. `magnitude` is the largest |tick| on the axis (0: |value|).
std::string formatTick(double value, double step, double magnitude = 0.0);

}  // namespace stewart
