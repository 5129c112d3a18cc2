#include "panels/plot_widget.hpp"

#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

// The widget runs in a real ImGui context without any renderer: frames are built and ended, and the mouse is
// driven through the 1.86 input fields between frames.
namespace stewart::panels {
namespace {

const ImVec2 kPlotSize{600, 400};

double relativeTolerance(double a, double b) {
  return 1e-9 * std::max({std::abs(a), std::abs(b), 1.0});
}

class PlotWidgetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    IMGUI_CHECKVERSION();
    context_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = {800, 600};
    io.DeltaTime = 1.0f / 60.0f;
    // What the OpenGL3 backend announces; lets long series exceed 64k vertices per draw list.
    io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
    unsigned char* pixels = nullptr;
    int width = 0, height = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);

    for (int i = 0; i <= 1000; ++i) {
      x_.push_back(i * 0.01);
      sine_.push_back(std::sin(x_.back()));
      cosine_.push_back(0.5 * std::cos(x_.back()));
    }
    series_.push_back({"actual", x_, sine_, 0, false});
    series_.push_back({"commanded", x_, cosine_, 0, true});
    config_.y_label = "position";
    config_.y_unit = "m";
    config_.cursor_x = 2.5;
    config_.markers_x = {1.0, 7.0};
    config_.y_limit_low = -0.9;
    config_.y_limit_high = 0.9;
  }

  void TearDown() override { ImGui::DestroyContext(context_); }

  PlotResult frame(ImVec2 size = kPlotSize) {
    ImGui::NewFrame();
    ImGui::SetNextWindowPos({0, 0});
    ImGui::SetNextWindowSize({800, 600});
    ImGui::Begin("host", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    const PlotResult result = plot("plot", config_, series_, view_, size);
    ImGui::End();
    ImGui::Render();
    return result;
  }

  // Two frames so the windows exist, then one that reports the layout.
  PlotResult settle() {
    frame();
    frame();
    return frame();
  }

  // A whole-pixel point at fractions of the plot area (ImGui 1.86 floors io.MousePos in NewFrame).
  static ImVec2 at(const PlotResult& r, float fx, float fy) {
    return {std::floor(r.area_min.x + fx * (r.area_max.x - r.area_min.x)),
            std::floor(r.area_min.y + fy * (r.area_max.y - r.area_min.y))};
  }

  // The pixel -> data map the header documents.
  double dataX(const PlotResult& r, double px) const {
    return view_.x_min + (px - r.area_min.x) / (double{r.area_max.x} - r.area_min.x) * (view_.x_max - view_.x_min);
  }
  double dataY(const PlotResult& r, double py) const {
    return view_.y_max - (py - r.area_min.y) / (double{r.area_max.y} - r.area_min.y) * (view_.y_max - view_.y_min);
  }

  void mouse(ImVec2 p, bool down = false) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = p;
    io.MouseDown[0] = down;
  }

  ImGuiContext* context_ = nullptr;
  std::vector<double> x_, sine_, cosine_;
  std::vector<PlotSeries> series_;
  PlotConfig config_;
  PlotView view_;
};

TEST_F(PlotWidgetTest, AutoFitContainsTheDataWithPadding) {
  const PlotResult r = settle();
  EXPECT_TRUE(view_.auto_fit);
  const double y_lo =
      std::min(*std::min_element(sine_.begin(), sine_.end()), *std::min_element(cosine_.begin(), cosine_.end()));
  const double y_hi =
      std::max(*std::max_element(sine_.begin(), sine_.end()), *std::max_element(cosine_.begin(), cosine_.end()));
  EXPECT_NEAR(view_.x_min, -0.5, 1e-12);
  EXPECT_NEAR(view_.x_max, 10.5, 1e-12);
  EXPECT_NEAR(view_.y_min, y_lo - 0.05 * (y_hi - y_lo), 1e-12);
  EXPECT_NEAR(view_.y_max, y_hi + 0.05 * (y_hi - y_lo), 1e-12);
  EXPECT_LT(view_.y_min, -0.99);  // sin reaches -1 near 4.71
  EXPECT_GT(view_.y_max, 1.0);
  // The area sits inside the 600 x 400 child with room for the axes.
  EXPECT_GT(r.area_min.x, 20.0f);
  EXPECT_GT(r.area_min.y, 8.0f);
  EXPECT_LE(r.area_max.x, 8.0f + kPlotSize.x);
  EXPECT_LT(r.area_max.y, 8.0f + kPlotSize.y - 20.0f);
  EXPECT_GT(r.area_max.x - r.area_min.x, 450.0f);
}

TEST_F(PlotWidgetTest, FitViewHandlesFlatAndEmptyData) {
  const std::vector<double> t{0, 1, 2}, flat{2, 2, 2}, zero{0, 0, 0};
  const std::vector<double> gappy{std::nan(""), 3, std::numeric_limits<double>::infinity()};
  PlotSeries s{"s", t, flat};
  PlotView v = fitView(std::span(&s, 1));
  EXPECT_TRUE(v.auto_fit);
  EXPECT_NEAR(v.y_min, 1.8, 1e-12);
  EXPECT_NEAR(v.y_max, 2.2, 1e-12);
  EXPECT_NEAR(v.x_min, -0.1, 1e-12);
  EXPECT_NEAR(v.x_max, 2.1, 1e-12);
  s.y = zero;
  v = fitView(std::span(&s, 1));
  EXPECT_DOUBLE_EQ(v.y_min, -1);
  EXPECT_DOUBLE_EQ(v.y_max, 1);
  s.y = gappy;  // only the finite sample (1, 3) counts: flat in both axes
  v = fitView(std::span(&s, 1));
  EXPECT_NEAR(v.x_min, 0.9, 1e-12);
  EXPECT_NEAR(v.x_max, 1.1, 1e-12);
  EXPECT_NEAR(v.y_min, 2.7, 1e-12);
  EXPECT_NEAR(v.y_max, 3.3, 1e-12);
  v = fitView({});
  EXPECT_EQ(v.x_min, 0);
  EXPECT_EQ(v.x_max, 1);
  EXPECT_EQ(v.y_min, 0);
  EXPECT_EQ(v.y_max, 1);
}

TEST_F(PlotWidgetTest, FullWidthWhenSizeXIsZero) {
  frame({0, 300});
  frame({0, 300});
  const PlotResult r = frame({0, 300});
  // Host window padding is 8 px each side, the plot keeps a 12 px right margin.
  const float padding = ImGui::GetStyle().WindowPadding.x;
  EXPECT_FLOAT_EQ(r.area_max.x, 800.0f - padding - 12.0f);
}

TEST_F(PlotWidgetTest, HoverMatchesThePixelToDataMap) {
  const PlotResult layout = settle();
  const ImVec2 p = at(layout, 0.37f, 0.61f);
  mouse(p);
  const PlotResult r = frame();
  ASSERT_TRUE(r.hovered);
  EXPECT_NEAR(r.hover_x, dataX(r, p.x), 1e-12);
  EXPECT_NEAR(r.hover_y, dataY(r, p.y), 1e-12);
  EXPECT_NEAR(r.hover_x, -0.5 + 0.37 * 11.0, 11.0 / (r.area_max.x - r.area_min.x));  // within a pixel
  EXPECT_FALSE(r.clicked);

  mouse({layout.area_min.x - 10.0f, p.y});  // over the y tick labels: not in the plot area
  EXPECT_FALSE(frame().hovered);
  mouse({-1000, -1000});
  EXPECT_FALSE(frame().hovered);
}

TEST_F(PlotWidgetTest, WheelZoomsBothAxesAboutTheMouse) {
  const PlotResult layout = settle();
  const ImVec2 p = at(layout, 0.3f, 0.7f);
  mouse(p);
  const PlotResult before = frame();
  const PlotView v0 = view_;
  ASSERT_TRUE(before.hovered);

  ImGui::GetIO().MouseWheel = 1.0f;
  const PlotResult after = frame();
  EXPECT_FALSE(view_.auto_fit);
  const double x_ratio = (view_.x_max - view_.x_min) / (v0.x_max - v0.x_min);
  const double y_ratio = (view_.y_max - view_.y_min) / (v0.y_max - v0.y_min);
  EXPECT_LT(x_ratio, 0.95);
  EXPECT_NEAR(x_ratio, y_ratio, 1e-12);
  // The data point under the mouse stays under the mouse.
  EXPECT_NEAR(after.hover_x, before.hover_x, relativeTolerance(after.hover_x, before.hover_x));
  EXPECT_NEAR(after.hover_y, before.hover_y, relativeTolerance(after.hover_y, before.hover_y));
  EXPECT_NEAR(dataX(after, p.x), before.hover_x, relativeTolerance(before.hover_x, 0));
  EXPECT_NEAR(dataY(after, p.y), before.hover_y, relativeTolerance(before.hover_y, 0));

  // Wheel down zooms back out by the same factor.
  ImGui::GetIO().MouseWheel = -1.0f;
  frame();
  EXPECT_NEAR(view_.x_max - view_.x_min, v0.x_max - v0.x_min, 1e-9);
  EXPECT_NEAR(view_.y_max - view_.y_min, v0.y_max - v0.y_min, 1e-9);
}

TEST_F(PlotWidgetTest, ShiftWheelZoomsXOnlyAndCtrlWheelYOnly) {
  const PlotResult layout = settle();
  mouse(at(layout, 0.5f, 0.5f));
  frame();
  const PlotView v0 = view_;
  ImGuiIO& io = ImGui::GetIO();
  io.KeyShift = true;
  io.MouseWheel = 2.0f;
  frame();
  io.KeyShift = false;
  EXPECT_LT(view_.x_max - view_.x_min, 0.9 * (v0.x_max - v0.x_min));
  EXPECT_DOUBLE_EQ(view_.y_min, v0.y_min);
  EXPECT_DOUBLE_EQ(view_.y_max, v0.y_max);

  const PlotView v1 = view_;
  io.KeyCtrl = true;
  io.MouseWheel = 1.0f;
  frame();
  io.KeyCtrl = false;
  EXPECT_DOUBLE_EQ(view_.x_min, v1.x_min);
  EXPECT_DOUBLE_EQ(view_.x_max, v1.x_max);
  EXPECT_LT(view_.y_max - view_.y_min, 0.9 * (v1.y_max - v1.y_min));
}

TEST_F(PlotWidgetTest, WheelOverAnAxisZoomsThatAxisOnly) {
  const PlotResult layout = settle();
  const PlotView v0 = view_;
  mouse({std::floor((layout.area_min.x + layout.area_max.x) * 0.5f), layout.area_max.y + 8.0f});  // x tick labels
  ImGui::GetIO().MouseWheel = 1.0f;
  frame();
  EXPECT_LT(view_.x_max - view_.x_min, 0.9 * (v0.x_max - v0.x_min));
  EXPECT_DOUBLE_EQ(view_.y_min, v0.y_min);
  EXPECT_DOUBLE_EQ(view_.y_max, v0.y_max);

  const PlotView v1 = view_;
  mouse({layout.area_min.x - 10.0f, std::floor((layout.area_min.y + layout.area_max.y) * 0.5f)});  // y labels
  ImGui::GetIO().MouseWheel = 1.0f;
  frame();
  EXPECT_DOUBLE_EQ(view_.x_min, v1.x_min);
  EXPECT_DOUBLE_EQ(view_.x_max, v1.x_max);
  EXPECT_LT(view_.y_max - view_.y_min, 0.9 * (v1.y_max - v1.y_min));
}

TEST_F(PlotWidgetTest, DragPansByTheDraggedDistance) {
  const PlotResult layout = settle();
  const ImVec2 start = at(layout, 0.4f, 0.4f);
  mouse(start);
  const PlotResult before = frame();
  const PlotView v0 = view_;
  const double x_per_px = (v0.x_max - v0.x_min) / (double{layout.area_max.x} - layout.area_min.x);
  const double y_per_px = (v0.y_max - v0.y_min) / (double{layout.area_max.y} - layout.area_min.y);

  mouse(start, true);
  frame();
  // Steps of 4 x 2.5 px: the first is below ImGui's 6 px drag threshold and must still count.
  ImVec2 p = start;
  for (int i = 0; i < 12; ++i) {
    p = {p.x + 4.0f, p.y - 2.5f};
    mouse(p, true);
    EXPECT_FALSE(frame().clicked);
  }
  mouse(p, false);
  const PlotResult released = frame();
  EXPECT_FALSE(released.clicked);  // a drag is not a click
  EXPECT_FALSE(view_.auto_fit);
  const double dx = p.x - start.x, dy = p.y - start.y;  // 48, -30
  EXPECT_NEAR(view_.x_min, v0.x_min - dx * x_per_px, 1e-9);
  EXPECT_NEAR(view_.x_max, v0.x_max - dx * x_per_px, 1e-9);
  EXPECT_NEAR(view_.y_min, v0.y_min + dy * y_per_px, 1e-9);
  EXPECT_NEAR(view_.y_max, v0.y_max + dy * y_per_px, 1e-9);
  // The grabbed data point followed the mouse.
  ASSERT_TRUE(released.hovered);
  EXPECT_NEAR(released.hover_x, before.hover_x, 1e-9);
  EXPECT_NEAR(released.hover_y, before.hover_y, 1e-9);
}

TEST_F(PlotWidgetTest, DoubleClickRestoresAutoFit) {
  const PlotResult layout = settle();
  const PlotView fitted = view_;
  const ImVec2 p = at(layout, 0.5f, 0.5f);
  mouse(p);
  ImGui::GetIO().MouseWheel = 3.0f;
  frame();
  ASSERT_FALSE(view_.auto_fit);
  ASSERT_LT(view_.x_max - view_.x_min, 0.7 * (fitted.x_max - fitted.x_min));

  mouse(p, true);
  frame();
  mouse(p, false);
  EXPECT_TRUE(frame().clicked);  // the first click of the pair is an ordinary click
  mouse(p, true);
  frame();
  EXPECT_TRUE(view_.auto_fit);
  mouse(p, false);
  EXPECT_FALSE(frame().clicked);  // the release that ends a double-click does not scrub
  EXPECT_TRUE(view_.auto_fit);
  EXPECT_DOUBLE_EQ(view_.x_min, fitted.x_min);
  EXPECT_DOUBLE_EQ(view_.x_max, fitted.x_max);
  EXPECT_DOUBLE_EQ(view_.y_min, fitted.y_min);
  EXPECT_DOUBLE_EQ(view_.y_max, fitted.y_max);
}

TEST_F(PlotWidgetTest, ClickWithoutDragReportsDataX) {
  const PlotResult layout = settle();
  const ImVec2 p = at(layout, 0.25f, 0.8f);
  mouse(p, true);
  EXPECT_FALSE(frame().clicked);           // pressing alone is not a click
  const ImVec2 q{p.x + 2.0f, p.y + 1.0f};  // a jitter below the drag threshold
  mouse(q, true);
  EXPECT_FALSE(frame().clicked);
  const PlotView v0 = view_;
  mouse(q, false);
  const PlotResult r = frame();
  ASSERT_TRUE(r.clicked);
  EXPECT_NEAR(r.clicked_x, dataX(r, q.x), 1e-12);
  EXPECT_NEAR(r.clicked_x, -0.5 + 0.25 * 11.0 + 2.0 * 11.0 / (r.area_max.x - r.area_min.x),
              11.0 / (r.area_max.x - r.area_min.x));  // within a pixel
  EXPECT_TRUE(view_.auto_fit);                        // no pan happened
  EXPECT_EQ(view_.x_min, v0.x_min);
  EXPECT_FALSE(frame().clicked);  // reported once
}

// Colour of vertices without the alpha byte (antialiased fringes fade alpha only).
ImU32 rgb(ImU32 c) {
  return c & ~IM_COL32_A_MASK;
}

TEST_F(PlotWidgetTest, LongSeriesAreDecimatedButKeepTheirPeaks) {
  constexpr ImU32 colour = IM_COL32(10, 200, 30, 255);
  std::vector<double> t(60000), y(60000, 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) * 1e-3;
  y[31234] = 1.0;  // a one-sample spike, far narrower than a pixel column
  series_ = {{"spike", t, y, colour, false}};
  config_ = PlotConfig{};
  const PlotResult r = settle();

  int series_vertices = 0;
  float top = std::numeric_limits<float>::max();
  const ImDrawData* data = ImGui::GetDrawData();
  for (int l = 0; l < data->CmdListsCount; ++l) {
    for (const ImDrawVert& v : data->CmdLists[l]->VtxBuffer) {
      if (rgb(v.col) != rgb(colour)) continue;
      ++series_vertices;
      top = std::min(top, v.pos.y);
    }
  }
  const float columns = r.area_max.x - r.area_min.x;
  EXPECT_GT(series_vertices, 0);
  EXPECT_LT(series_vertices, static_cast<int>(2 * columns * 4 + 64));  // min/max per column, 4 vertices each
  const float spike_px = r.area_min.y + static_cast<float>((view_.y_max - 1.0) / (view_.y_max - view_.y_min)) *
                                            (r.area_max.y - r.area_min.y);
  EXPECT_NEAR(top, spike_px, 2.0f);  // line thickness plus antialiasing fringe
}

TEST_F(PlotWidgetTest, DenseDashedSeriesStayWithinAVertexBudget) {
  // Full-height noise at 1 kHz: dashes along the path would cut it into tens of thousands of pieces.
  constexpr ImU32 colour = IM_COL32(200, 20, 180, 255);
  std::vector<double> t(60000), y(60000);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = static_cast<double>(i) * 1e-3;
    y[i] = (i * 7919 % 1000) / 1000.0;
  }
  series_ = {{"noisy commanded", t, y, colour, true}};
  config_ = PlotConfig{};
  const PlotResult r = settle();
  int vertices = 0;
  const ImDrawData* data = ImGui::GetDrawData();
  for (int l = 0; l < data->CmdListsCount; ++l) {
    for (const ImDrawVert& v : data->CmdLists[l]->VtxBuffer) vertices += rgb(v.col) == rgb(colour) ? 1 : 0;
  }
  const float columns = r.area_max.x - r.area_min.x;
  EXPECT_GT(vertices, static_cast<int>(columns));  // it is drawn
  EXPECT_LT(vertices, static_cast<int>(2 * columns * 4 * 1.5f));
}

TEST_F(PlotWidgetTest, GapsAndUnsortedDataDraw) {
  const std::vector<double> t{0, 1, 2, 3, 4, 5}, y{0, 1, std::nan(""), 3, 4, std::nan("")};
  const std::vector<double> scatter_x{3, 1, 2}, scatter_y{1, 2, 3};
  series_ = {{"gappy", t, y}, {"scatter", scatter_x, scatter_y, 0, true}, {"", {}, {}}};
  const PlotResult layout = settle();
  mouse(at(layout, 0.5f, 0.5f));
  const PlotResult r = frame();
  EXPECT_TRUE(r.hovered);
  // Points with a NaN y do not count: x spans 0..4 (x = 5 has no value).
  EXPECT_NEAR(view_.x_min, -0.2, 1e-12);
  EXPECT_NEAR(view_.x_max, 4.2, 1e-12);
  EXPECT_NEAR(view_.y_min, -0.2, 1e-12);
  EXPECT_NEAR(view_.y_max, 4.2, 1e-12);
}

TEST(PlotPalette, CyclesAndIsOpaque) {
  EXPECT_EQ(plotPaletteColour(0), plotPaletteColour(8));
  EXPECT_NE(plotPaletteColour(0), plotPaletteColour(1));
  EXPECT_EQ(plotPaletteColour(-1), plotPaletteColour(7));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(plotPaletteColour(i) & IM_COL32_A_MASK, IM_COL32_A_MASK);
}

}  // namespace
}  // namespace stewart::panels
