#pragma once
// Axis ticks and number formatting for the plot widget. Pure C++ (no ImGui), so it is testable on its own.

#include <string>
#include <vector>

namespace stewart::panels {

// Tick positions on one axis and the spacing between them.
struct Ticks {
  std::vector<double> values;
  double step = 0;
};

// "Nice" tick values (1, 2, 5 x 10^k steps) covering [lo, hi], about target_count of them, all inside [lo, hi].
// lo > hi is treated as [hi, lo]; lo == hi gives the single value lo (with a step from its magnitude); a
// non-finite bound gives no ticks.
Ticks niceTicks(double lo, double hi, int target_count);

// Text for a tick value given the step: enough decimals for the step, never "-0", exponent form for
// |value| >= 1e6 or step < 1e-4. formatTick(0.25, 0.05) == "0.25", formatTick(1500, 500) == "1500".
std::string formatTick(double value, double step);

// Read-out text with 4 significant digits and the unit: formatValue(0.012345, "m") == "0.01235 m".
// NaN gives "-" (no value there).
std::string formatValue(double value, const std::string& unit);

}  // namespace stewart::panels
