#pragma once
// Draws a stewart::Chart (engine/plot/chart.hpp) with OpenGL 3.3 core into the
// currently bound framebuffer: white background, axes box with ticks, tick
// labels and light grid lines, axis labels (the y label rotated), title,
// series as polylines clipped to the plot area (NaN breaks a line), limits as
// horizontal lines and a legend at the top right inside the plot.
//
//   OffscreenRenderer renderer(1200, 600);
//   Image image = renderer.renderChart(chart);     // reuses its context
//   writeChartPng(chart, "leg_lengths.png");       // batch use
//
// chartLayout() gives the plot rectangle and ranges the renderer uses, so that
// tests and a GUI can map data to pixels.

#include <filesystem>
#include <vector>

#include "app/render/font_atlas.hpp"
#include "app/render/gl_api.hpp"
#include "app/render/image.hpp"
#include "engine/plot/chart.hpp"

namespace stewart::render {

// Where a chart of width x height pixels puts things. Coordinates are image
// pixels: x right, y down from the top row (like Image); pixel (c, r) covers
// [c, c + 1) x [r, r + 1).
struct ChartLayout {
  int width = 0, height = 0;
  // The plot area (inside the axes box).
  double left = 0, top = 0, right = 0, bottom = 0;
  // Axis ranges (chartRanges) and the ticks drawn, within the ranges.
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  std::vector<double> x_ticks, y_ticks;
  // Legend box; empty (all 0) without a legend.
  double legend_left = 0, legend_top = 0, legend_right = 0, legend_bottom = 0;

  double pixelX(double x) const { return left + (x - x_min) / (x_max - x_min) * (right - left); }
  double pixelY(double y) const { return bottom - (y - y_min) / (y_max - y_min) * (bottom - top); }
  double dataX(double px) const { return x_min + (px - left) / (right - left) * (x_max - x_min); }
  double dataY(double py) const { return y_min + (bottom - py) / (bottom - top) * (y_max - y_min); }
};

// "time [s]", "stroke [mm]"; the label alone without a unit.
std::string axisLabel(const std::string& label, const std::string& unit);

// Throws stewart::InputError if the default font is missing (FontAtlas).
ChartLayout chartLayout(const Chart& chart, int width, int height);
ChartLayout chartLayout(const Chart& chart, int width, int height, const FontAtlas& font);

class ChartRenderer {
 public:
  // Compiles the shaders and uploads the font atlas in the current context.
  // Throws std::runtime_error on GL failure, stewart::InputError if the font
  // file is missing. `font` must outlive the renderer.
  explicit ChartRenderer(const GlApi& gl, const FontAtlas& font = FontAtlas::shared());
  // The context of construction must be current.
  ~ChartRenderer();
  ChartRenderer(const ChartRenderer&) = delete;
  ChartRenderer& operator=(const ChartRenderer&) = delete;

  // Clears to white and draws the chart into the bound framebuffer, viewport
  // (0, 0, width, height). Leaves depth test, scissor and blending disabled.
  void draw(const Chart& chart, int width, int height);

 private:
  GlApi gl_;
  const FontAtlas& font_;
  unsigned line_program_ = 0, text_program_ = 0;
  unsigned line_vao_ = 0, line_vbo_ = 0, text_vao_ = 0, text_vbo_ = 0, atlas_texture_ = 0;
  int u_text_colour_ = -1, u_atlas_ = -1;
  std::vector<float> clipped_vertices_, overlay_vertices_, text_vertices_;  // reused between frames
};

// One chart as an image (4x MSAA), through a renderer kept for the process
// and reused while the size stays the same, so batch calls share one OSMesa
// context. With an OffscreenRenderer of your own, call its renderChart().
Image renderChart(const Chart& chart, int width, int height);
// renderChart + writePng (atomic). Throws stewart::InputError naming the file.
void writeChartPng(const Chart& chart, const std::filesystem::path& path, int width = 1200, int height = 600);

}  // namespace stewart::render
