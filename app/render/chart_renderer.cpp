#include "app/render/chart_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "app/render/embedded_shaders.hpp"
#include "app/render/gl_program.hpp"
#include "app/render/offscreen_renderer.hpp"

namespace stewart::render {

namespace {

// Layout constants, pixels.
constexpr double kOuterMargin = 10;
constexpr double kTickLength = 5;
constexpr double kTickLabelGap = 4;
constexpr double kAxisLabelGap = 6;
constexpr double kTitleGap = 10;
constexpr double kLegendInset = 8;
constexpr double kLegendPadding = 6;
constexpr double kLegendSwatch = 28;
// Colours.
constexpr Rgba kText{0.1f, 0.1f, 0.1f, 1.0f};
constexpr Rgba kAxes{0.15f, 0.15f, 0.15f, 1.0f};
constexpr Rgba kGrid{0.87f, 0.87f, 0.87f, 1.0f};
constexpr Rgba kLegendFill{1.0f, 1.0f, 1.0f, 0.9f};
constexpr Rgba kLegendBorder{0.6f, 0.6f, 0.6f, 1.0f};

struct P {
  double x, y;
};

// Pixel-space triangles (x right, y down) as clip-space vertices for the line
// shaders: x, y, z, w, r, g, b, a.
class Batch {
 public:
  Batch(std::vector<float>& out, int width, int height) : out_(out), w_(width), h_(height) {}

  void vertex(P p, const Rgba& c) {
    const float x = static_cast<float>(2.0 * p.x / w_ - 1.0), y = static_cast<float>(1.0 - 2.0 * p.y / h_);
    out_.insert(out_.end(), {x, y, 0.0f, 1.0f, c.r, c.g, c.b, c.a});
  }
  void quad(P a, P b, P c, P d, const Rgba& colour) {
    for (P p : {a, b, c, a, c, d}) vertex(p, colour);
  }
  void rect(double x0, double y0, double x1, double y1, const Rgba& colour) {
    quad({x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, colour);
  }
  // A straight piece of width `w`; `cap` extends both ends by half the width.
  void segment(P a, P b, double w, const Rgba& colour, bool cap) {
    const double dx = b.x - a.x, dy = b.y - a.y, length = std::hypot(dx, dy);
    if (!(length > 1e-9)) return;
    const double ux = dx / length, uy = dy / length, h = 0.5 * w;
    const double sx = -uy * h, sy = ux * h, ax = cap ? ux * h : 0.0, ay = cap ? uy * h : 0.0;
    quad({a.x - sx - ax, a.y - sy - ay}, {b.x - sx + ax, b.y - sy + ay}, {b.x + sx + ax, b.y + sy + ay},
         {a.x + sx - ax, a.y + sy - ay}, colour);
  }
  // 1-pixel lines on pixel centres, crisp without antialiasing blur.
  void hline(double x0, double x1, double y, const Rgba& colour) {
    const double c = std::floor(y) + 0.5;
    rect(x0, c - 0.5, x1, c + 0.5, colour);
  }
  void vline(double x, double y0, double y1, const Rgba& colour) {
    const double c = std::floor(x) + 0.5;
    rect(c - 0.5, y0, c + 0.5, y1, colour);
  }

 private:
  std::vector<float>& out_;
  double w_, h_;
};

// Liang-Barsky: the part [t0, t1] of a->b inside the box; false if none.
bool clipSegment(P a, P b, double x0, double y0, double x1, double y1, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, r);
    } else {
      t1 = std::min(t1, r);
    }
    if (t0 > t1) return false;
  }
  return true;
}

// A polyline (one NaN-free run) in pixels, clipped to `box`, solid or dashed.
class Stroke {
 public:
  Stroke(Batch& batch, double width, const Rgba& colour, bool dashed, const double (&box)[4])
      : batch_(batch), width_(width), colour_(colour), dashed_(dashed), box_(box) {
    dash_ = std::max(7.0, 4.0 * width);
    gap_ = std::max(5.0, 2.5 * width);
  }

  void add(P a, P b) {
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    if (!std::isfinite(length)) return;
    double t0 = 0, t1 = 1;
    if (clipSegment(a, b, box_[0], box_[1], box_[2], box_[3], t0, t1) && length > 0.0) {
      auto at = [&](double t) { return P{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; };
      if (!dashed_) {
        batch_.segment(at(t0), at(t1), width_, colour_, true);
      } else {
        // The dash pattern runs along the whole (unclipped) line.
        const double period = dash_ + gap_;
        double s = t0 * length;
        const double end = t1 * length;
        while (s < end) {
          const double phase = std::fmod(phase_ + s, period);
          if (phase < dash_) {
            const double piece_end = std::min(end, s + (dash_ - phase));
            batch_.segment(at(s / length), at(piece_end / length), width_, colour_, false);
            s = piece_end;
          } else {
            s += period - phase;
          }
        }
      }
    }
    phase_ = std::fmod(phase_ + length, dash_ + gap_);
  }

 private:
  Batch& batch_;
  double width_;
  Rgba colour_;
  bool dashed_;
  const double (&box_)[4];
  double dash_ = 7, gap_ = 5, phase_ = 0;
};

struct LegendEntry {
  std::string name;
  Rgba colour;
  double width;
  bool dashed;
};

Rgba colourOf(const ChartSeries& s, int index) {
  // A series left at the default (white, invisible on white) gets the palette.
  if (s.colour.r >= 1.0f && s.colour.g >= 1.0f && s.colour.b >= 1.0f) return seriesColour(index);
  return s.colour;
}

std::vector<LegendEntry> legendEntries(const Chart& chart) {
  std::vector<LegendEntry> entries;
  if (!chart.legend) return entries;
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const ChartSeries& s = chart.series[i];
    if (!s.name.empty()) {
      entries.push_back(
          {s.name, colourOf(s, static_cast<int>(i)), std::max(1.0, static_cast<double>(s.width_px)), s.dashed});
    }
  }
  for (const ChartLimit& l : chart.limits) {
    if (!l.name.empty()) entries.push_back({l.name, l.colour, 1.5, l.dashed});
  }
  return entries;
}

// Ticks inside [lo, hi]; asks for more when the range's ends are not ticks
// of the target's step and too few remain inside.
std::vector<double> ticksWithin(double lo, double hi, int target) {
  std::vector<double> ticks;
  for (int t = target; t <= target + 8; ++t) {
    ticks = niceTicks(lo, hi, t);
    const double eps = 1e-9 * (hi - lo);
    std::erase_if(ticks, [&](double v) { return v < lo - eps || v > hi + eps; });
    if (ticks.size() >= 3) break;
  }
  return ticks;
}

double tickStep(const std::vector<double>& ticks) {
  return ticks.size() >= 2 ? ticks[1] - ticks[0] : 0.0;
}

double tickMagnitude(const std::vector<double>& ticks) {
  double m = 0.0;
  for (double t : ticks) m = std::max(m, std::abs(t));
  return m;
}

std::string tickLabel(double value, const std::vector<double>& ticks) {
  return formatTick(value, tickStep(ticks), tickMagnitude(ticks));
}

double legendRowHeight(const FontAtlas& font) {
  return std::ceil(font.lineHeight()) + 2.0;
}

}  // namespace

std::string axisLabel(const std::string& label, const std::string& unit) {
  if (unit.empty()) return label;
  if (label.empty()) return "[" + unit + "]";
  return label + " [" + unit + "]";
}

ChartLayout chartLayout(const Chart& chart, int width, int height) {
  return chartLayout(chart, width, height, FontAtlas::shared());
}

ChartLayout chartLayout(const Chart& chart, int width, int height, const FontAtlas& font) {
  ChartLayout l;
  l.width = width;
  l.height = height;
  const auto ranges = chartRanges(chart);
  l.x_min = ranges[0];
  l.x_max = ranges[1];
  l.y_min = ranges[2];
  l.y_max = ranges[3];
  if (!(l.x_min < l.x_max) || !std::isfinite(l.x_max - l.x_min)) l.x_min = 0, l.x_max = 1;
  if (!(l.y_min < l.y_max) || !std::isfinite(l.y_max - l.y_min)) l.y_min = 0, l.y_max = 1;

  const double line = std::ceil(font.lineHeight());
  l.top = kOuterMargin + (chart.title.empty() ? 0.0 : std::ceil(font.lineHeight(TextSize::Large)) + kTitleGap) +
          std::ceil(0.5 * font.capHeight());
  const bool x_label = !axisLabel(chart.x_label, chart.x_unit).empty();
  const bool y_label = !axisLabel(chart.y_label, chart.y_unit).empty();
  l.bottom = height - (kOuterMargin + kTickLength + kTickLabelGap + line + (x_label ? kAxisLabelGap + line : 0.0));
  l.bottom = std::max(l.bottom, l.top + 1.0);
  l.y_ticks = ticksWithin(l.y_min, l.y_max, std::clamp(static_cast<int>((l.bottom - l.top) / 70.0), 3, 10));

  double label_width = 0.0;
  for (double t : l.y_ticks) label_width = std::max(label_width, double(font.measureText(tickLabel(t, l.y_ticks))));
  l.left = std::ceil(kOuterMargin + (y_label ? line + kAxisLabelGap : 0.0) + label_width + kTickLabelGap + kTickLength);
  // Room for half of a tick label centred on the right edge.
  const double last_label = font.measureText(formatTick(l.x_max, (l.x_max - l.x_min) / 10.0, std::abs(l.x_max)));
  l.right = width - std::ceil(std::max(kOuterMargin + 6.0, kOuterMargin + 0.5 * last_label));
  l.right = std::max(l.right, l.left + 1.0);
  l.x_ticks = ticksWithin(l.x_min, l.x_max, std::clamp(static_cast<int>((l.right - l.left) / 100.0), 3, 12));

  const std::vector<LegendEntry> entries = legendEntries(chart);
  if (!entries.empty()) {
    double text_width = 0.0;
    for (const LegendEntry& e : entries) text_width = std::max(text_width, double(font.measureText(e.name)));
    const double box_w = std::ceil(2 * kLegendPadding + kLegendSwatch + kLegendPadding + text_width);
    const double box_h = std::ceil(2 * kLegendPadding + entries.size() * legendRowHeight(font));
    l.legend_right = l.right - kLegendInset;
    l.legend_left = l.legend_right - box_w;
    l.legend_top = l.top + kLegendInset;
    l.legend_bottom = l.legend_top + box_h;
  }
  return l;
}

ChartRenderer::ChartRenderer(const GlApi& gl, const FontAtlas& font) : gl_(gl), font_(font) {
  line_program_ = linkProgram(gl_, shaders::k_line_vertex, shaders::k_line_fragment, "chart line");
  try {
    text_program_ = linkProgram(gl_, shaders::k_text_vertex, shaders::k_text_fragment, "chart text");
  } catch (...) {
    gl_.DeleteProgram(line_program_);
    throw;
  }
  u_text_colour_ = gl_.GetUniformLocation(text_program_, "u_colour");
  u_atlas_ = gl_.GetUniformLocation(text_program_, "u_atlas");

  gl_.GenVertexArrays(1, &line_vao_);
  gl_.GenBuffers(1, &line_vbo_);
  gl_.BindVertexArray(line_vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 8 * sizeof(float), nullptr);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 8 * sizeof(float), reinterpret_cast<void*>(4 * sizeof(float)));

  gl_.GenVertexArrays(1, &text_vao_);
  gl_.GenBuffers(1, &text_vbo_);
  gl_.BindVertexArray(text_vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, text_vbo_);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 4 * sizeof(float), reinterpret_cast<void*>(2 * sizeof(float)));
  gl_.BindVertexArray(0);

  gl_.GenTextures(1, &atlas_texture_);
  gl_.BindTexture(GL_TEXTURE_2D, atlas_texture_);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, font_.atlasWidth(), font_.atlasHeight(), 0, GL_RED, GL_UNSIGNED_BYTE,
                 font_.atlasPixels().data());
  // Glyph quads sit on whole pixels and map 1:1 onto the atlas.
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl_.BindTexture(GL_TEXTURE_2D, 0);
  checkGlError(gl_, "ChartRenderer setup");
}

ChartRenderer::~ChartRenderer() {
  gl_.DeleteTextures(1, &atlas_texture_);
  gl_.DeleteBuffers(1, &line_vbo_);
  gl_.DeleteBuffers(1, &text_vbo_);
  gl_.DeleteVertexArrays(1, &line_vao_);
  gl_.DeleteVertexArrays(1, &text_vao_);
  gl_.DeleteProgram(line_program_);
  gl_.DeleteProgram(text_program_);
}

void ChartRenderer::draw(const Chart& chart, int width, int height) {
  if (width <= 0 || height <= 0) return;
  const ChartLayout l = chartLayout(chart, width, height, font_);
  clipped_vertices_.clear();
  overlay_vertices_.clear();
  text_vertices_.clear();
  Batch clipped(clipped_vertices_, width, height), overlay(overlay_vertices_, width, height);

  // Text as clip-space glyph quads; rotated text turns 90 degrees counter-
  // clockwise about the pen start (reads bottom to top).
  auto text = [&](const std::string& s, double x, double baseline, TextSize size, bool rotated = false) {
    const double ax = std::round(x), ay = std::round(baseline);
    const std::vector<GlyphQuad> quads = font_.layout(s, 0.0f, 0.0f, size);
    auto emit = [&](float qx, float qy, float u, float v) {
      const double px = rotated ? ax + qy : ax + qx, py = rotated ? ay - qx : ay + qy;
      text_vertices_.insert(text_vertices_.end(), {static_cast<float>(2.0 * px / width - 1.0),
                                                   static_cast<float>(1.0 - 2.0 * py / height), u, v});
    };
    for (const GlyphQuad& q : quads) {
      emit(q.x0, q.y0, q.s0, q.t0);
      emit(q.x1, q.y0, q.s1, q.t0);
      emit(q.x1, q.y1, q.s1, q.t1);
      emit(q.x0, q.y0, q.s0, q.t0);
      emit(q.x1, q.y1, q.s1, q.t1);
      emit(q.x0, q.y1, q.s0, q.t1);
    }
  };
  const double cap = font_.capHeight();

  // Grid at the ticks.
  for (double t : l.x_ticks) clipped.vline(l.pixelX(t), l.top, l.bottom, kGrid);
  for (double t : l.y_ticks) clipped.hline(l.left, l.right, l.pixelY(t), kGrid);

  // Limits, then series, clipped to a box a little larger than the plot (the
  // scissor does the exact clip; the box keeps coordinates finite).
  const double margin = 50.0;
  const double box[4] = {l.left - margin, l.top - margin, l.right + margin, l.bottom + margin};
  for (const ChartLimit& limit : chart.limits) {
    if (!std::isfinite(limit.y)) continue;
    const double py = std::floor(std::clamp(l.pixelY(limit.y), -1e6, 1e6)) + 0.5;  // crisp: on a pixel row
    Stroke stroke(clipped, 1.5, limit.colour, limit.dashed, box);
    stroke.add({l.left, py}, {l.right, py});
  }
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const ChartSeries& s = chart.series[i];
    const Rgba colour = colourOf(s, static_cast<int>(i));
    const double w = std::clamp(static_cast<double>(s.width_px), 1.0, 50.0);
    const std::size_t n = std::min(s.x.size(), s.y.size());
    std::size_t i0 = 0;
    while (i0 < n) {
      // One run of finite samples [i0, i1).
      while (i0 < n && !(std::isfinite(s.x[i0]) && std::isfinite(s.y[i0]))) ++i0;
      std::size_t i1 = i0;
      while (i1 < n && std::isfinite(s.x[i1]) && std::isfinite(s.y[i1])) ++i1;
      if (i1 == i0) break;
      auto pixel = [&](std::size_t k) { return P{l.pixelX(s.x[k]), l.pixelY(s.y[k])}; };
      if (i1 - i0 == 1) {
        const P p = pixel(i0);  // an isolated sample: a dot
        if (p.x > box[0] && p.x < box[2] && p.y > box[1] && p.y < box[3]) {
          const double r = w + 0.5;
          clipped.rect(p.x - r, p.y - r, p.x + r, p.y + r, colour);
        }
      } else {
        Stroke stroke(clipped, w, colour, s.dashed, box);
        for (std::size_t k = i0 + 1; k < i1; ++k) stroke.add(pixel(k - 1), pixel(k));
      }
      i0 = i1;
    }
  }

  // Axes box, ticks and tick labels.
  overlay.hline(l.left - 0.5, l.right + 0.5, l.top, kAxes);
  overlay.hline(l.left - 0.5, l.right + 0.5, l.bottom, kAxes);
  overlay.vline(l.left, l.top, l.bottom + 1.0, kAxes);
  overlay.vline(l.right, l.top, l.bottom + 1.0, kAxes);
  const double x_tick_baseline = std::floor(l.bottom) + 1 + kTickLength + kTickLabelGap + std::ceil(font_.ascent());
  for (double t : l.x_ticks) {
    const double px = l.pixelX(t);
    overlay.vline(px, std::floor(l.bottom) + 1, std::floor(l.bottom) + 1 + kTickLength, kAxes);
    const std::string label = tickLabel(t, l.x_ticks);
    text(label, std::floor(px) + 0.5 - 0.5 * font_.measureText(label), x_tick_baseline, TextSize::Normal);
  }
  for (double t : l.y_ticks) {
    const double py = l.pixelY(t);
    overlay.hline(std::floor(l.left) - kTickLength, std::floor(l.left), py, kAxes);
    const std::string label = tickLabel(t, l.y_ticks);
    text(label, std::floor(l.left) - kTickLength - kTickLabelGap - font_.measureText(label),
         std::floor(py) + 0.5 + 0.5 * cap, TextSize::Normal);
  }

  // Axis labels and title.
  const std::string x_label = axisLabel(chart.x_label, chart.x_unit);
  if (!x_label.empty()) {
    text(x_label, 0.5 * (l.left + l.right) - 0.5 * font_.measureText(x_label),
         x_tick_baseline + font_.descent() + kAxisLabelGap + std::ceil(font_.ascent()), TextSize::Normal);
  }
  const std::string y_label = axisLabel(chart.y_label, chart.y_unit);
  if (!y_label.empty()) {
    text(y_label, kOuterMargin + std::ceil(font_.ascent()), 0.5 * (l.top + l.bottom) + 0.5 * font_.measureText(y_label),
         TextSize::Normal, true);
  }
  if (!chart.title.empty()) {
    const double w = font_.measureText(chart.title, TextSize::Large);
    const double centre = std::clamp(0.5 * (l.left + l.right), 0.5 * w, std::max(0.5 * w, width - 0.5 * w));
    text(chart.title, centre - 0.5 * w, kOuterMargin + std::ceil(font_.ascent(TextSize::Large)), TextSize::Large);
  }

  // Legend.
  const std::vector<LegendEntry> entries = legendEntries(chart);
  if (!entries.empty()) {
    overlay.rect(l.legend_left, l.legend_top, l.legend_right, l.legend_bottom, kLegendFill);
    overlay.hline(l.legend_left, l.legend_right, l.legend_top, kLegendBorder);
    overlay.hline(l.legend_left, l.legend_right, l.legend_bottom - 1, kLegendBorder);
    overlay.vline(l.legend_left, l.legend_top, l.legend_bottom, kLegendBorder);
    overlay.vline(l.legend_right - 1, l.legend_top, l.legend_bottom, kLegendBorder);
    const double row = legendRowHeight(font_);
    const double legend_box[4] = {l.legend_left, l.legend_top, l.legend_right, l.legend_bottom};
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const LegendEntry& e = entries[k];
      const double centre = std::floor(l.legend_top + kLegendPadding + (static_cast<double>(k) + 0.5) * row) + 0.5;
      const double x0 = l.legend_left + kLegendPadding;
      Stroke swatch(overlay, std::min(e.width, 6.0), e.colour, e.dashed, legend_box);
      swatch.add({x0, centre}, {x0 + kLegendSwatch, centre});
      text(e.name, x0 + kLegendSwatch + kLegendPadding, centre + 0.5 * cap, TextSize::Normal);
    }
  }
  // Draw: clipped lines, overlay, text.
  gl_.Viewport(0, 0, width, height);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.Disable(GL_CULL_FACE);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl_.Enable(GL_BLEND);
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  gl_.UseProgram(line_program_);
  gl_.BindVertexArray(line_vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  auto drawLines = [&](const std::vector<float>& vertices) {
    if (vertices.empty()) return;
    gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
                   GL_STREAM_DRAW);
    gl_.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices.size() / 8));
  };
  const int sx = static_cast<int>(std::floor(l.left)), sy = static_cast<int>(std::floor(height - l.bottom));
  gl_.Enable(GL_SCISSOR_TEST);
  gl_.Scissor(sx, sy, std::max(0, static_cast<int>(std::ceil(l.right)) - sx),
              std::max(0, static_cast<int>(std::ceil(height - l.top)) - sy));
  drawLines(clipped_vertices_);
  gl_.Disable(GL_SCISSOR_TEST);
  drawLines(overlay_vertices_);

  if (!text_vertices_.empty()) {
    gl_.UseProgram(text_program_);
    gl_.BindVertexArray(text_vao_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, text_vbo_);
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, atlas_texture_);
    gl_.Uniform1i(u_atlas_, 0);
    gl_.Uniform4f(u_text_colour_, kText.r, kText.g, kText.b, kText.a);
    gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(text_vertices_.size() * sizeof(float)),
                   text_vertices_.data(), GL_STREAM_DRAW);
    gl_.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(text_vertices_.size() / 4));
    gl_.BindTexture(GL_TEXTURE_2D, 0);
  }
  gl_.Disable(GL_BLEND);
  gl_.BindVertexArray(0);
  gl_.UseProgram(0);
  checkGlError(gl_, "ChartRenderer::draw");
}

namespace {

std::mutex g_chart_mutex;
// Deliberately never destroyed at exit (GL objects die with the process;
// tearing down OSMesa during static destruction is not worth the risk).
OffscreenRenderer* g_chart_renderer = nullptr;

}  // namespace

Image renderChart(const Chart& chart, int width, int height) {
  std::lock_guard lock(g_chart_mutex);
  if (g_chart_renderer == nullptr || g_chart_renderer->width() != width || g_chart_renderer->height() != height) {
    delete g_chart_renderer;
    g_chart_renderer = nullptr;
    g_chart_renderer = new OffscreenRenderer(width, height);
  }
  return g_chart_renderer->renderChart(chart);
}

void writeChartPng(const Chart& chart, const std::filesystem::path& path, int width, int height) {
  writePng(renderChart(chart, width, height), path);
}

}  // namespace stewart::render
