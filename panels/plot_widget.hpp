#pragma once
// A line-plot widget for Dear ImGui 1.86 (Debian has no ImPlot), drawn with the window's draw list.

#include <imgui.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace stewart::panels {

// One line of a plot. x and y have the same length; x is expected ascending (time), which enables the fast
// paths (visible-range search, per-column decimation); unsorted x is drawn point by point.
struct PlotSeries {
  std::string label;             // legend text
  std::span<const double> x, y;  // same length; NaN in y breaks the line
  uint32_t colour = 0;           // ImU32 (IM_COL32); 0 = next colour of a fixed palette
  bool dashed = false;           // e.g. "commanded" beside "actual"
};

struct PlotConfig {
  std::string x_label = "time", x_unit = "s", y_label, y_unit;  // axis titles read "time [s]"
  std::optional<double> cursor_x;                               // vertical line: the timeline's current time
  std::vector<double> markers_x;                                // red vertical ticks at the bottom: limit violations
  std::optional<double> y_limit_low, y_limit_high;              // dashed red horizontal lines (actuator limits)
  bool legend = true;
};

// Zoom/pan state the caller owns (one per plot). auto_fit: fit to the data every frame until the user
// zooms or pans; double-click in the plot returns to auto_fit.
struct PlotView {
  bool auto_fit = true;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
};

struct PlotResult {
  bool hovered = false;             // mouse over the plot area (inside the axes)
  double hover_x = 0, hover_y = 0;  // data coordinates under the mouse
  bool clicked = false;             // left click (not a drag) at data x (to scrub time)
  double clicked_x = 0;
  // Plot area (inside the axes) in screen pixels this frame: data x_min..x_max maps to area_min.x..area_max.x
  // and y_max..y_min to area_min.y..area_max.y. Lets a caller draw overlays in data coordinates.
  ImVec2 area_min{0, 0}, area_max{0, 0};
};

// The fixed palette used for series with colour 0, cycling; a caller can use it to pair series by colour.
uint32_t plotPaletteColour(int index);

// The view fitted to the data: finite data range plus 5 % padding on each side; a flat range v gets +-|v|*0.1
// (+-1 when v is 0); no finite data gives 0..1. auto_fit is true in the result.
PlotView fitView(std::span<const PlotSeries> series);

// Draws the plot in a child region of `size` (size.x <= 0: full available width; size.y <= 0: available
// height). Interaction: mouse wheel zooms both axes about the mouse (Shift+wheel or wheel over the x axis:
// x only; Ctrl+wheel or wheel over the y axis: y only), left-drag pans, double-click re-fits, hover shows a
// vertical guide and a read-out box with, for every series, its label and the y value interpolated at the
// mouse x (formatValue with the y unit) and the x value.
PlotResult plot(const char* id, const PlotConfig& config, std::span<const PlotSeries> series, PlotView& view,
                ImVec2 size);

}  // namespace stewart::panels
