#include "panels/plot_widget.hpp"

#include <imgui_internal.h>  // SetItemUsingMouseWheel: keeps the wheel from scrolling the parent window

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "panels/plot_ticks.hpp"

namespace stewart::panels {
namespace {

constexpr float kPad = 4.0f;
constexpr float kTickLength = 4.0f;
constexpr float kSeriesThickness =
    1.0f;  // integer: ImGui draws it with its textured anti-aliasing (2 vertices per point)
constexpr float kDash = 6.0f, kGap = 4.0f;
constexpr double kWheelZoomFactor = 0.85;  // span multiplier per wheel notch up
constexpr ImU32 kLimitColour = IM_COL32(230, 60, 60, 220);
constexpr ImU32 kMarkerColour = IM_COL32(235, 50, 50, 255);
constexpr ImU32 kCursorColour = IM_COL32(255, 200, 60, 230);
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Distinct hues that read on ImGui's dark and light styles.
constexpr std::array<ImU32, 8> kPalette = {
    IM_COL32(76, 154, 255, 255),  IM_COL32(255, 140, 50, 255),  IM_COL32(80, 200, 100, 255),
    IM_COL32(235, 80, 90, 255),   IM_COL32(170, 120, 230, 255), IM_COL32(190, 140, 100, 255),
    IM_COL32(240, 120, 200, 255), IM_COL32(60, 210, 210, 255),
};

ImVec2 add(ImVec2 a, ImVec2 b) {
  return {a.x + b.x, a.y + b.y};
}

bool inside(ImVec2 p, ImVec2 lo, ImVec2 hi) {
  return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
}

// Data <-> screen map of the plot area.
struct Mapping {
  ImVec2 min, max;
  double x0, x1, y0, y1;

  double width() const { return max.x - min.x; }
  double height() const { return max.y - min.y; }
  double rawPx(double x) const { return min.x + (x - x0) / (x1 - x0) * width(); }
  double rawPy(double y) const { return max.y - (y - y0) / (y1 - y0) * height(); }
  // Points far outside are pulled in so float vertex coordinates stay precise; only off-screen slopes change.
  float px(double x) const { return static_cast<float>(std::clamp(rawPx(x), min.x - 1e4, max.x + 1e4)); }
  float py(double y) const { return static_cast<float>(std::clamp(rawPy(y), min.y - 1e4, max.y + 1e4)); }
  double dataX(float sx) const { return x0 + (sx - min.x) / width() * (x1 - x0); }
  double dataY(float sy) const { return y1 - (sy - min.y) / height() * (y1 - y0); }
};

std::size_t pointCount(const PlotSeries& s) {
  return std::min(s.x.size(), s.y.size());
}

bool ascending(const PlotSeries& s) {
  return std::is_sorted(s.x.begin(), s.x.begin() + pointCount(s));
}

std::string axisTitle(const std::string& label, const std::string& unit) {
  if (unit.empty()) return label;
  return label.empty() ? "[" + unit + "]" : label + " [" + unit + "]";
}

// Widens [lo, hi] for display: 5 % padding, a flat range +-10 % (+-1 at zero), nothing finite 0..1.
void padRange(double& lo, double& hi) {
  if (!(lo <= hi)) {
    lo = 0, hi = 1;
    return;
  }
  const double span = hi - lo;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (span <= magnitude * 1e-12) {
    const double half = lo != 0 ? std::abs(lo) * 0.1 : 1.0;
    lo -= half, hi += half;
  } else {
    lo -= 0.05 * span, hi += 0.05 * span;
  }
}

bool validView(const PlotView& v) {
  return std::isfinite(v.x_min) && std::isfinite(v.x_max) && std::isfinite(v.y_min) && std::isfinite(v.y_max) &&
         v.x_max > v.x_min && v.y_max > v.y_min;
}

// Scales [lo, hi] by `factor` about `anchor`, keeping the span inside what doubles can resolve.
void zoomRange(double& lo, double& hi, double anchor, double factor) {
  const double span = hi - lo;
  const double magnitude = std::max({std::abs(lo), std::abs(hi), 1e-300});
  const double new_span = std::clamp(span * factor, magnitude * 1e-12, 1e300);
  const double applied = new_span / span;
  lo = anchor - (anchor - lo) * applied;
  hi = anchor + (hi - anchor) * applied;
}

// Screen points of one series into `out`, NaN points marking breaks. Ascending x: only the visible index range
// (plus one neighbour each side), and beyond ~2 points per pixel column only each column's min and max in
// index order, which keeps the envelope of 60 000 samples exact at a few thousand vertices.
void buildPolyline(const PlotSeries& s, bool sorted, const Mapping& m, std::vector<ImVec2>& out) {
  out.clear();
  const std::size_t n = pointCount(s);
  std::size_t begin = 0, end = n;
  if (sorted) {
    const auto first = s.x.begin();
    begin = static_cast<std::size_t>(std::lower_bound(first, first + n, m.x0) - first);
    end = static_cast<std::size_t>(std::upper_bound(first, first + n, m.x1) - first);
    begin = begin > 0 ? begin - 1 : 0;
    end = std::min(n, end + 1);
  }
  const auto columns = static_cast<std::size_t>(std::max(1.0, m.width()));
  const bool decimate = sorted && end - begin > 2 * columns;
  const double column_scale = m.width() / (m.x1 - m.x0);
  const ImVec2 gap{kNaN, kNaN};
  auto finite = [](double v) { return std::abs(v) <= std::numeric_limits<double>::max(); };  // false for NaN

  std::size_t i = begin;
  while (i < end) {
    const double x = s.x[i], y = s.y[i];
    if (!finite(x) || !finite(y)) {
      if (out.empty() || !std::isnan(out.back().x)) out.push_back(gap);
      ++i;
      continue;
    }
    if (!decimate) {
      out.push_back({m.px(x), m.py(y)});
      ++i;
      continue;
    }
    // One pixel column per pass: a tight scan up to the column's right edge. Truncation rather than floor()
    // (a libm call): only the neighbour left of the area can be negative, and it joining column 0 is invisible.
    const auto column = static_cast<long long>(std::clamp((x - m.x0) * column_scale, -1e15, 1e15));
    const double column_end = m.x0 + static_cast<double>(column + 1) / column_scale;
    std::size_t i_min = i, i_max = i;
    double y_min = y, y_max = y;
    for (++i; i < end && s.x[i] < column_end; ++i) {
      const double v = s.y[i];
      if (!finite(v)) break;
      if (v < y_min) y_min = v, i_min = i;
      if (v > y_max) y_max = v, i_max = i;
    }
    const std::size_t a = std::min(i_min, i_max), b = std::max(i_min, i_max);
    const ImVec2 pa{m.px(s.x[a]), m.py(s.y[a])};
    out.push_back(pa);
    // A column whose samples span less than a pixel needs one point: smooth curves cost half the vertices
    // (llvmpipe draws every one of them each frame).
    if (b != a) {
      const ImVec2 pb{m.px(s.x[b]), m.py(s.y[b])};
      if (std::abs(pb.y - pa.y) >= 1.0f) out.push_back(pb);
    }
  }
}

// A dashed open polyline; the dash phase runs on across vertices so corners do not restart it.
void addDashedPolyline(ImDrawList* dl, const ImVec2* pts, int count, ImU32 colour, float thickness, float dash,
                       float gap) {
  std::vector<ImVec2> piece;
  bool on = true;
  float left = dash;  // length remaining in the current dash or gap
  piece.push_back(pts[0]);
  for (int i = 1; i < count; ++i) {
    ImVec2 a = pts[i - 1];
    const ImVec2 b = pts[i];
    float length = std::hypot(b.x - a.x, b.y - a.y);
    while (length > left) {
      const float t = left / length;
      const ImVec2 cut{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
      if (on) {
        piece.push_back(cut);
        dl->AddPolyline(piece.data(), static_cast<int>(piece.size()), colour, ImDrawFlags_None, thickness);
        piece.clear();
      } else {
        piece.push_back(cut);
      }
      on = !on;
      length -= left;
      left = on ? dash : gap;
      a = cut;
    }
    left -= length;
    if (on) piece.push_back(b);
  }
  if (on && piece.size() >= 2) {
    dl->AddPolyline(piece.data(), static_cast<int>(piece.size()), colour, ImDrawFlags_None, thickness);
  }
}

// Dashes laid out along screen x rather than along the path, for series with ascending x: a dense signal that
// zig-zags within each pixel column would otherwise be cut into thousands of tiny dashes. Dash k covers
// [origin + k * period, origin + k * period + dash), so the pattern stays put as the data changes.
void addXDashedPolyline(ImDrawList* dl, const ImVec2* pts, int count, ImU32 colour, float thickness, float origin) {
  const double period = kDash + kGap;
  // Boundary j: even = a dash starts, odd = it ends.
  auto boundary = [&](long long j) { return origin + static_cast<double>(j / 2) * period + (j % 2 ? kDash : 0.0); };
  const double k = std::floor((pts[0].x - origin) / period);
  long long j = 2 * static_cast<long long>(k) + 1;
  if (pts[0].x >= boundary(j)) ++j;
  bool on = j % 2 != 0;  // the next boundary ends a dash, so we are inside one
  std::vector<ImVec2> piece;
  if (on) piece.push_back(pts[0]);
  for (int i = 1; i < count; ++i) {
    const ImVec2 a = pts[i - 1], b = pts[i];
    for (double cut_x = boundary(j); cut_x < b.x; cut_x = boundary(++j)) {
      const float t = static_cast<float>((cut_x - a.x) / (b.x - a.x));  // b.x > cut_x >= a.x here
      const ImVec2 cut{static_cast<float>(cut_x), a.y + (b.y - a.y) * t};
      piece.push_back(cut);
      if (on) {
        dl->AddPolyline(piece.data(), static_cast<int>(piece.size()), colour, ImDrawFlags_None, thickness);
        piece.clear();
      }
      on = !on;
    }
    if (on) piece.push_back(b);
  }
  if (on && piece.size() >= 2) {
    dl->AddPolyline(piece.data(), static_cast<int>(piece.size()), colour, ImDrawFlags_None, thickness);
  }
}

void addLine(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 colour, float thickness, bool dashed) {
  if (dashed) {
    const ImVec2 pts[2] = {a, b};
    addDashedPolyline(dl, pts, 2, colour, thickness, kDash, kGap);
  } else {
    dl->AddLine(a, b, colour, thickness);
  }
}

float pathLength(const ImVec2* pts, int count) {
  float length = 0;
  for (int i = 1; i < count; ++i) length += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
  return length;
}

// Draws the runs between NaN breaks; a lone point becomes a dot so isolated samples stay visible. Dashes follow
// the path unless it is far longer than the plot is wide (a dense, noisy signal), where x-spaced dashes keep the
// vertex count bounded.
void drawPolyline(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 colour, bool dashed, bool sorted,
                  float dash_origin, float area_width) {
  std::size_t start = 0;
  for (std::size_t i = 0; i <= pts.size(); ++i) {
    if (i < pts.size() && !std::isnan(pts[i].x)) continue;
    const int count = static_cast<int>(i - start);
    if (count == 1) {
      dl->AddCircleFilled(pts[start], kSeriesThickness, colour);
    } else if (count >= 2 && dashed && sorted && pathLength(&pts[start], count) > 10 * area_width) {
      addXDashedPolyline(dl, &pts[start], count, colour, kSeriesThickness, dash_origin);
    } else if (count >= 2 && dashed) {
      addDashedPolyline(dl, &pts[start], count, colour, kSeriesThickness, kDash, kGap);
    } else if (count >= 2) {
      dl->AddPolyline(&pts[start], count, colour, ImDrawFlags_None, kSeriesThickness);
    }
    start = i + 1;
  }
}

// y of the series at x: linear between the neighbouring samples (ascending x), NaN outside the data or next to
// a gap; unsorted x takes the sample nearest in x.
double valueAt(const PlotSeries& s, bool sorted, double x) {
  const std::size_t n = pointCount(s);
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  if (!sorted) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < n; ++i) {
      if (std::abs(s.x[i] - x) < std::abs(s.x[best] - x)) best = i;
    }
    return s.y[best];
  }
  const auto first = s.x.begin();
  const auto i1 = static_cast<std::size_t>(std::lower_bound(first, first + n, x) - first);
  if (i1 == n) return std::numeric_limits<double>::quiet_NaN();
  if (s.x[i1] == x) return s.y[i1];
  if (i1 == 0) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t i0 = i1 - 1;
  const double t = (x - s.x[i0]) / (s.x[i1] - s.x[i0]);
  return s.y[i0] + t * (s.y[i1] - s.y[i0]);
}

// Ticks for an axis of `pixels` length: about one per `spacing` pixels.
Ticks axisTicks(double lo, double hi, double pixels, double spacing) {
  return niceTicks(lo, hi, std::max(2, static_cast<int>(pixels / spacing)));
}

std::vector<std::string> tickLabels(const Ticks& t) {
  std::vector<std::string> labels;
  labels.reserve(t.values.size());
  for (double v : t.values) labels.push_back(formatTick(v, t.step));
  return labels;
}

float maxTextWidth(const std::vector<std::string>& texts) {
  float w = 0;
  for (const auto& t : texts) w = std::max(w, ImGui::CalcTextSize(t.c_str()).x);
  return w;
}

ImU32 seriesColour(const PlotSeries& s, int& next_auto) {
  return s.colour != 0 ? s.colour : plotPaletteColour(next_auto++);
}

void drawLegend(ImDrawList* dl, const Mapping& m, std::span<const PlotSeries> series,
                const std::vector<ImU32>& colours) {
  const float line_h = ImGui::GetTextLineHeight();
  const float swatch = 20.0f;
  float text_w = 0;
  int rows = 0;
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    text_w = std::max(text_w, ImGui::CalcTextSize(s.label.c_str()).x);
    ++rows;
  }
  if (rows == 0) return;
  const ImVec2 size{kPad * 3 + swatch + text_w, kPad * 2 + line_h * static_cast<float>(rows)};
  const ImVec2 hi{m.max.x - kPad * 2, m.min.y + kPad * 2 + size.y};
  const ImVec2 lo{hi.x - size.x, m.min.y + kPad * 2};
  dl->AddRectFilled(lo, hi, ImGui::GetColorU32(ImGuiCol_WindowBg, 0.85f), 3.0f);
  dl->AddRect(lo, hi, ImGui::GetColorU32(ImGuiCol_Border), 3.0f);
  float y = lo.y + kPad;
  for (std::size_t i = 0; i < series.size(); ++i) {
    if (series[i].label.empty()) continue;
    const float mid = std::floor(y + line_h * 0.5f) + 0.5f;
    addLine(dl, {lo.x + kPad, mid}, {lo.x + kPad + swatch, mid}, colours[i], 2.0f, series[i].dashed);
    dl->AddText({lo.x + kPad * 2 + swatch, y}, ImGui::GetColorU32(ImGuiCol_Text), series[i].label.c_str());
    y += line_h;
  }
}

void drawReadout(ImDrawList* dl, const Mapping& m, const PlotConfig& config, std::span<const PlotSeries> series,
                 const std::vector<ImU32>& colours, const std::vector<bool>& sorted, ImVec2 mouse, double x) {
  const float line_h = ImGui::GetTextLineHeight();
  const float swatch = 12.0f;
  std::vector<std::string> lines;
  lines.push_back((config.x_label.empty() ? std::string("x") : config.x_label) + ": " + formatValue(x, config.x_unit));
  for (std::size_t i = 0; i < series.size(); ++i) {
    // Unlabelled series are numbered (appending, as "#" + to_string trips a GCC 12 -Wrestrict false positive).
    std::string line = series[i].label;
    if (line.empty()) line.append("#").append(std::to_string(i + 1));
    line.append(": ").append(formatValue(valueAt(series[i], sorted[i], x), config.y_unit));
    lines.push_back(std::move(line));
  }
  const ImVec2 size{kPad * 3 + swatch + maxTextWidth(lines), kPad * 2 + line_h * static_cast<float>(lines.size())};
  ImVec2 lo{mouse.x + 14.0f, mouse.y + 14.0f};
  if (lo.x + size.x > m.max.x) lo.x = mouse.x - 14.0f - size.x;
  lo.x = std::max(lo.x, m.min.x);
  lo.y = std::max(m.min.y, std::min(lo.y, m.max.y - size.y));
  const ImVec2 hi = add(lo, size);
  dl->AddRectFilled(lo, hi, ImGui::GetColorU32(ImGuiCol_PopupBg), 3.0f);
  dl->AddRect(lo, hi, ImGui::GetColorU32(ImGuiCol_Border), 3.0f);
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  const float text_x = lo.x + kPad * 2 + swatch;
  for (std::size_t row = 0; row < lines.size(); ++row) {
    const float y = lo.y + kPad + line_h * static_cast<float>(row);
    if (row > 0) {
      const float mid = std::floor(y + line_h * 0.5f) + 0.5f;
      addLine(dl, {lo.x + kPad, mid}, {lo.x + kPad + swatch, mid}, colours[row - 1], 2.0f, false);
    }
    dl->AddText({text_x, y}, text, lines[row].c_str());
  }
}

// Finite range of one series into lo/hi: x over the samples whose y is finite too. The common case (ascending,
// finite x, no infinities) costs one branch-free pass over y, which the compiler vectorises: NaN drops out of
// the comparisons by itself. Anything else takes the sample-by-sample path.
void accumulateRange(const PlotSeries& s, bool sorted, double& x_lo, double& x_hi, double& y_lo, double& y_hi) {
  const std::size_t n = pointCount(s);
  if (sorted) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < n; ++i) {
      const double y = s.y[i];
      lo = y < lo ? y : lo;
      hi = y > hi ? y : hi;
    }
    std::size_t first = 0, last = n;
    while (first < n && std::isnan(s.y[first])) ++first;
    while (last > first && std::isnan(s.y[last - 1])) --last;
    if (first == last) return;  // no value at all
    const double x_first = s.x[first], x_last = s.x[last - 1];
    if (std::isfinite(lo) && std::isfinite(hi) && std::isfinite(x_first) && std::isfinite(x_last)) {
      x_lo = std::min(x_lo, x_first), x_hi = std::max(x_hi, x_last);
      y_lo = std::min(y_lo, lo), y_hi = std::max(y_hi, hi);
      return;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double x = s.x[i], y = s.y[i];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  }
}

PlotView fitSeries(std::span<const PlotSeries> series, const std::vector<bool>& sorted) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double x_lo = inf, x_hi = -inf, y_lo = inf, y_hi = -inf;
  for (std::size_t i = 0; i < series.size(); ++i) accumulateRange(series[i], sorted[i], x_lo, x_hi, y_lo, y_hi);
  padRange(x_lo, x_hi);
  padRange(y_lo, y_hi);
  return PlotView{true, x_lo, x_hi, y_lo, y_hi};
}

}  // namespace

uint32_t plotPaletteColour(int index) {
  const int n = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(((index % n) + n) % n)];
}

PlotView fitView(std::span<const PlotSeries> series) {
  std::vector<bool> sorted;
  for (const auto& s : series) sorted.push_back(ascending(s));
  return fitSeries(series, sorted);
}

PlotResult plot(const char* id, const PlotConfig& config, std::span<const PlotSeries> series, PlotView& view,
                ImVec2 size) {
  PlotResult result;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (size.x <= 0) size.x = avail.x;
  if (size.y <= 0) size.y = avail.y;
  size.x = std::max(size.x, 120.0f);
  size.y = std::max(size.y, 90.0f);
  if (!ImGui::BeginChild(id, size, false, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) {
    ImGui::EndChild();
    return result;
  }
  const ImVec2 frame_min = ImGui::GetWindowPos();
  const ImVec2 frame_size = ImGui::GetWindowSize();
  const ImVec2 frame_max = add(frame_min, frame_size);

  std::vector<ImU32> colours;
  std::vector<bool> sorted;
  int next_auto = 0;
  for (const auto& s : series) {
    colours.push_back(seriesColour(s, next_auto));
    sorted.push_back(ascending(s));
  }
  if (view.auto_fit || !validView(view)) view = fitSeries(series, sorted);

  // Layout: the y tick labels set the left margin, so the y ticks come first (they need only the height).
  const float line_h = ImGui::GetTextLineHeight();
  const std::string y_title = axisTitle(config.y_label, config.y_unit);
  const std::string x_title = axisTitle(config.x_label, config.x_unit);
  const float top = std::floor(y_title.empty() ? kPad + line_h * 0.5f : kPad * 2 + line_h);
  const float bottom = std::floor(kTickLength + kPad + line_h + (x_title.empty() ? kPad : kPad * 2 + line_h));
  const float plot_h = std::max(10.0f, frame_size.y - top - bottom);
  constexpr double kYTickSpacing = 40.0, kXTickSpacing = 90.0;
  Ticks y_ticks = axisTicks(view.y_min, view.y_max, plot_h, kYTickSpacing);
  const float left = std::floor(kPad * 2 + kTickLength + std::max(maxTextWidth(tickLabels(y_ticks)), line_h));
  const float right = 12.0f;
  const ImVec2 area_min{frame_min.x + left, frame_min.y + top};
  const ImVec2 area_max{std::max(area_min.x + 10.0f, frame_max.x - right), area_min.y + plot_h};
  result.area_min = area_min;
  result.area_max = area_max;
  const float area_w = area_max.x - area_min.x;

  // One invisible button over the whole frame owns the mouse: it stops the window from moving on drag and
  // tells a click from a drag.
  ImGui::SetCursorScreenPos(frame_min);
  const bool released = ImGui::InvisibleButton("##plot", frame_size);
  ImGui::SetItemUsingMouseWheel();
  const bool item_hovered = ImGui::IsItemHovered();
  ImGuiIO& io = ImGui::GetIO();
  ImGuiStorage* storage = ImGui::GetStateStorage();
  const ImGuiID dragged_key = ImGui::GetID("##dragged");
  const ImGuiID double_key = ImGui::GetID("##double");
  const ImVec2 mouse = io.MousePos;
  const bool mouse_in_area = inside(mouse, area_min, area_max);
  auto mapping = [&] { return Mapping{area_min, area_max, view.x_min, view.x_max, view.y_min, view.y_max}; };

  if (ImGui::IsItemActivated()) {
    storage->SetBool(dragged_key, false);
    storage->SetBool(double_key, ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left));
  }
  if (item_hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) view = fitSeries(series, sorted);

  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    // The first dragging frame applies the whole movement since the press, later ones the per-frame delta,
    // so the pan equals the dragged distance although ImGui holds drags back until a threshold.
    const ImVec2 delta =
        storage->GetBool(dragged_key) ? io.MouseDelta : ImGui::GetMouseDragDelta(ImGuiMouseButton_Left);
    storage->SetBool(dragged_key, true);
    if (delta.x != 0 || delta.y != 0) {
      const double dx = double{delta.x} / area_w * (view.x_max - view.x_min);
      const double dy = double{delta.y} / plot_h * (view.y_max - view.y_min);
      view.x_min -= dx, view.x_max -= dx;
      view.y_min += dy, view.y_max += dy;
      view.auto_fit = false;
    }
  }

  float wheel = io.MouseWheel;
  if (wheel == 0 && io.KeyShift) wheel = io.MouseWheelH;  // some systems turn Shift+wheel into a horizontal one
  if (item_hovered && wheel != 0) {
    bool zoom_x = true, zoom_y = true;
    if (io.KeyShift && !io.KeyCtrl) {
      zoom_y = false;
    } else if (io.KeyCtrl && !io.KeyShift) {
      zoom_x = false;
    } else if (mouse.y > area_max.y && mouse.x >= area_min.x) {
      zoom_y = false;  // over the x axis
    } else if (mouse.x < area_min.x && mouse.y <= area_max.y) {
      zoom_x = false;  // over the y axis
    }
    const Mapping m = mapping();
    const double factor = std::pow(kWheelZoomFactor, static_cast<double>(wheel));
    if (zoom_x) zoomRange(view.x_min, view.x_max, m.dataX(mouse.x), factor);
    if (zoom_y) zoomRange(view.y_min, view.y_max, m.dataY(mouse.y), factor);
    view.auto_fit = false;
  }

  const Mapping m = mapping();
  if (released && mouse_in_area && !storage->GetBool(dragged_key) && !storage->GetBool(double_key)) {
    result.clicked = true;
    result.clicked_x = m.dataX(mouse.x);
  }
  result.hovered = item_hovered && mouse_in_area;
  if (result.hovered) {
    result.hover_x = m.dataX(mouse.x);
    result.hover_y = m.dataY(mouse.y);
  }

  // Ticks of the view after this frame's input; the area stays as laid out so the input above stays exact.
  y_ticks = axisTicks(view.y_min, view.y_max, plot_h, kYTickSpacing);
  Ticks x_ticks = axisTicks(view.x_min, view.x_max, area_w, kXTickSpacing);
  std::vector<std::string> x_labels = tickLabels(x_ticks);
  const float x_label_w = maxTextWidth(x_labels);
  if ((x_label_w + 12.0f) * static_cast<float>(x_labels.size()) > area_w) {
    x_ticks = axisTicks(view.x_min, view.x_max, area_w, x_label_w + 16.0f);
    x_labels = tickLabels(x_ticks);
  }
  const std::vector<std::string> y_labels = tickLabels(y_ticks);

  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 text_colour = ImGui::GetColorU32(ImGuiCol_Text);
  const ImU32 grid_colour = ImGui::GetColorU32(ImGuiCol_Text, 0.10f);
  const ImU32 axis_colour = ImGui::GetColorU32(ImGuiCol_Text, 0.45f);
  dl->AddRectFilled(area_min, area_max, ImGui::GetColorU32(ImGuiCol_FrameBg));

  dl->PushClipRect(area_min, area_max, true);
  for (double v : x_ticks.values) {
    const float x = std::floor(m.px(v)) + 0.5f;
    dl->AddLine({x, area_min.y}, {x, area_max.y}, grid_colour);
  }
  for (double v : y_ticks.values) {
    const float y = std::floor(m.py(v)) + 0.5f;
    dl->AddLine({area_min.x, y}, {area_max.x, y}, grid_colour);
  }
  for (const auto& limit : {config.y_limit_low, config.y_limit_high}) {
    if (!limit || !std::isfinite(*limit)) continue;
    const float y = std::floor(m.py(*limit)) + 0.5f;
    addLine(dl, {area_min.x, y}, {area_max.x, y}, kLimitColour, 1.5f, true);
  }
  std::vector<ImVec2> points;
  for (std::size_t i = 0; i < series.size(); ++i) {
    buildPolyline(series[i], sorted[i], m, points);
    drawPolyline(dl, points, colours[i], series[i].dashed, sorted[i], area_min.x, area_w);
  }
  for (double x : config.markers_x) {
    if (!std::isfinite(x) || x < view.x_min || x > view.x_max) continue;
    const float px = m.px(x);
    dl->AddLine({px, area_max.y - 9.0f}, {px, area_max.y}, kMarkerColour, 2.0f);
  }
  if (config.cursor_x && std::isfinite(*config.cursor_x)) {
    const float px = std::floor(m.px(*config.cursor_x)) + 0.5f;
    dl->AddLine({px, area_min.y}, {px, area_max.y}, kCursorColour, 1.5f);
  }
  if (result.hovered) {
    const float px = std::floor(mouse.x) + 0.5f;
    dl->AddLine({px, area_min.y}, {px, area_max.y}, ImGui::GetColorU32(ImGuiCol_Text, 0.35f));
  }
  if (config.legend) drawLegend(dl, m, series, colours);
  dl->PopClipRect();

  dl->AddRect(area_min, area_max, axis_colour);
  const float label_top = area_max.y + kTickLength + kPad * 0.5f;
  for (std::size_t i = 0; i < x_ticks.values.size(); ++i) {
    const float x = std::floor(m.px(x_ticks.values[i])) + 0.5f;
    dl->AddLine({x, area_max.y}, {x, area_max.y + kTickLength}, axis_colour);
    const float w = ImGui::CalcTextSize(x_labels[i].c_str()).x;
    const float lx = std::clamp(x - w * 0.5f, frame_min.x, frame_max.x - w);
    dl->AddText({lx, label_top}, text_colour, x_labels[i].c_str());
  }
  for (std::size_t i = 0; i < y_ticks.values.size(); ++i) {
    const float y = std::floor(m.py(y_ticks.values[i])) + 0.5f;
    dl->AddLine({area_min.x - kTickLength, y}, {area_min.x, y}, axis_colour);
    const float w = ImGui::CalcTextSize(y_labels[i].c_str()).x;
    const float ly = std::clamp(y - line_h * 0.5f, frame_min.y, frame_max.y - line_h);
    dl->AddText({area_min.x - kTickLength - kPad - w, ly}, text_colour, y_labels[i].c_str());
  }
  if (!x_title.empty()) {
    const float w = ImGui::CalcTextSize(x_title.c_str()).x;
    const float x = std::max(frame_min.x, (area_min.x + area_max.x - w) * 0.5f);
    dl->AddText({x, label_top + line_h + kPad}, text_colour, x_title.c_str());
  }
  if (!y_title.empty()) dl->AddText({frame_min.x + kPad, frame_min.y + kPad}, text_colour, y_title.c_str());

  if (result.hovered) drawReadout(dl, m, config, series, colours, sorted, mouse, result.hover_x);

  ImGui::EndChild();
  return result;
}

}  // namespace stewart::panels
