#include "app/render/chart_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "app/render/offscreen_renderer.hpp"
#include "render_test_support.hpp"

namespace stewart::render {
namespace {

using test::byteOf;

constexpr int kW = 1200, kH = 600;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool near(const std::uint8_t* p, const Rgba& c, int tolerance) {
  return std::abs(p[0] - byteOf(c.r)) <= tolerance && std::abs(p[1] - byteOf(c.g)) <= tolerance &&
         std::abs(p[2] - byteOf(c.b)) <= tolerance;
}

bool dark(const std::uint8_t* p) {
  return p[0] < 90 && p[1] < 90 && p[2] < 90;
}

ChartSeries sine(const Rgba& colour, bool gap = false) {
  ChartSeries s;
  s.name = gap ? "sin(t), gap" : "sin(t)";
  s.colour = colour;
  s.width_px = 2.0f;
  for (int i = 0; i <= 1000; ++i) {
    const double t = 0.01 * i;
    s.x.push_back(t);
    s.y.push_back(gap && t > 4.0 && t < 6.0 ? kNan : std::sin(t));
  }
  return s;
}

Chart sineChart(bool gap = false) {
  Chart chart;
  chart.title = "Leg 1 stroke";
  chart.y_label = "stroke";
  chart.y_unit = "mm";
  chart.series.push_back(sine(seriesColour(0), gap));
  chart.limits.push_back({"stroke max", 1.2});
  return chart;
}

// Mean centre row of the pixels near `colour` in column x, or -1.
double colourRow(const Image& image, int x, const Rgba& colour, int top, int bottom) {
  double sum = 0;
  int count = 0;
  for (int y = top; y < bottom; ++y) {
    if (near(image.pixel(x, y), colour, 40)) {
      sum += y + 0.5;
      ++count;
    }
  }
  return count > 0 ? sum / count : -1.0;
}

TEST(ChartRendererTest, SineAndLimitWhereTheLayoutSays) {
  const Chart chart = sineChart();
  OffscreenRenderer renderer(kW, kH);
  const Image image = renderer.renderChart(chart);
  test::save(image, "chart_sine");
  ASSERT_EQ(image.width, kW);
  ASSERT_EQ(image.height, kH);
  const ChartLayout l = chartLayout(chart, kW, kH);
  EXPECT_GT(l.left, 30);
  EXPECT_LT(l.right, kW - 5);
  EXPECT_GT(l.top, 20);  // room for the title
  EXPECT_LT(l.bottom, kH - 30);
  EXPECT_LE(l.y_min, -1.0);
  EXPECT_GE(l.y_max, 1.2);
  EXPECT_GE(l.x_ticks.size(), 3u);
  EXPECT_GE(l.y_ticks.size(), 3u);

  const int top = static_cast<int>(l.top) + 1, bottom = static_cast<int>(l.bottom);
  for (double t : {0.5, 1.57, 2.5, 3.3, 4.7, 6.0, 7.5}) {
    const int column = static_cast<int>(std::floor(l.pixelX(t)));
    const double row = colourRow(image, column, seriesColour(0), top, bottom);
    ASSERT_GE(row, 0) << "no series pixel at t = " << t;
    EXPECT_NEAR(row, l.pixelY(std::sin(t)), 3.0) << "t = " << t;
  }
  // The limit: red along its row (dashed: most columns), left of the legend.
  const int limit_row = static_cast<int>(std::floor(l.pixelY(1.2)));
  int red = 0, columns = 0;
  for (int x = static_cast<int>(l.left) + 2; x < static_cast<int>(l.legend_left) - 2; ++x) {
    ++columns;
    for (int y = limit_row - 1; y <= limit_row + 1; ++y) {
      const std::uint8_t* p = image.pixel(x, y);
      if (p[0] > p[1] + 80 && p[0] > p[2] + 80) {
        ++red;
        break;
      }
    }
  }
  EXPECT_GT(red, columns * 4 / 10);
  EXPECT_LT(red, columns * 9 / 10);  // dashed, not solid
  // Title: dark text pixels above the plot.
  int title_pixels = 0;
  for (int y = 0; y < static_cast<int>(l.top) - 4; ++y) {
    for (int x = 0; x < kW; ++x) title_pixels += dark(image.pixel(x, y)) ? 1 : 0;
  }
  EXPECT_GT(title_pixels, 50);
  // Tick labels below the axis and the rotated y label left of them.
  int below = 0, left_strip = 0;
  for (int y = bottom + 6; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) below += dark(image.pixel(x, y)) ? 1 : 0;
  }
  for (int y = top; y < bottom; ++y) {
    for (int x = 0; x < 28; ++x) left_strip += dark(image.pixel(x, y)) ? 1 : 0;
  }
  EXPECT_GT(below, 200);
  EXPECT_GT(left_strip, 50);
  // Background white, axes box dark.
  const std::uint8_t* corner = image.pixel(kW - 1, kH - 1);
  EXPECT_EQ(corner[0], 255);
  EXPECT_EQ(corner[2], 255);
  EXPECT_TRUE(dark(image.pixel(static_cast<int>(l.left), (top + bottom) / 2)));
  // Legend box: entries inside it (the swatch colours).
  bool legend_blue = false;
  for (int y = static_cast<int>(l.legend_top); y < static_cast<int>(l.legend_bottom); ++y) {
    for (int x = static_cast<int>(l.legend_left); x < static_cast<int>(l.legend_left) + 40; ++x) {
      legend_blue = legend_blue || near(image.pixel(x, y), seriesColour(0), 40);
    }
  }
  EXPECT_TRUE(legend_blue);
}

TEST(ChartRendererTest, NanBreaksTheLine) {
  const Chart chart = sineChart(true);
  OffscreenRenderer renderer(kW, kH);
  const Image image = renderer.renderChart(chart);
  test::save(image, "chart_nan_gap");
  const ChartLayout l = chartLayout(chart, kW, kH);
  const int top = static_cast<int>(l.top) + 1, bottom = static_cast<int>(l.bottom);
  for (double t : {4.3, 5.0, 5.7}) {
    EXPECT_LT(colourRow(image, static_cast<int>(l.pixelX(t)), seriesColour(0), top, bottom), 0) << t;
  }
  for (double t : {3.0, 7.0}) {
    EXPECT_GE(colourRow(image, static_cast<int>(l.pixelX(t)), seriesColour(0), top, bottom), 0) << t;
  }
}

TEST(ChartRendererTest, DegenerateChartsDrawAxes) {
  OffscreenRenderer renderer(400, 300);
  std::vector<std::pair<std::string, Chart>> charts;
  charts.emplace_back("empty", Chart{});
  {
    Chart c;
    c.series.push_back({"nan", {0, 1, 2}, {kNan, kNan, kNan}, seriesColour(1)});
    charts.emplace_back("nan_only", c);
    c.series[0] = {"one point", {1.0}, {2.0}, seriesColour(2)};
    charts.emplace_back("single_point", c);
    c.series[0] = {"flat", {0, 1, 2}, {5, 5, 5}, seriesColour(3)};
    charts.emplace_back("flat", c);
    c.series[0] = {"huge", {0, 1, 2}, {-3e12, 1e12, 7e12}, seriesColour(4)};
    charts.emplace_back("huge", c);
    c.series[0] = {"tiny", {0, 1e-6, 2e-6}, {1e-9, -2e-9, 3e-9}, seriesColour(5), 1.0f, true};
    charts.emplace_back("tiny", c);
    c.series[0] = {"mismatched", {0, 1, 2, 3}, {1, 2}, seriesColour(6)};
    c.y_min = 0.0;  // fixed range, data far outside
    c.y_max = 1e-300;
    c.series.push_back({"outside", {0, 1}, {1e300, -1e300}, seriesColour(7)});
    c.limits.push_back({"inf", std::numeric_limits<double>::infinity()});
    charts.emplace_back("outside", c);
  }
  for (const auto& [name, chart] : charts) {
    SCOPED_TRACE(name);
    Image image;
    ASSERT_NO_THROW(image = renderer.renderChart(chart));
    test::save(image, "chart_degenerate_" + name);
    const ChartLayout l = chartLayout(chart, 400, 300);
    EXPECT_LT(l.left, l.right);
    EXPECT_LT(l.top, l.bottom);
    EXPECT_TRUE(dark(image.pixel(static_cast<int>(l.left), static_cast<int>(0.5 * (l.top + l.bottom)))));
    EXPECT_TRUE(dark(image.pixel(static_cast<int>(0.5 * (l.left + l.right)), static_cast<int>(l.bottom))));
  }
}

TEST(ChartRendererTest, SharesTheRendererWithScenes) {
  OffscreenRenderer renderer(320, 240);
  Scene scene = test::straightOnScene();
  const Image before = renderer.render(scene);
  renderer.renderChart(sineChart());
  const Image after = renderer.render(scene);
  EXPECT_EQ(compareImages(after, before, 0).fraction_differing, 0.0);
}

TEST(ChartRendererTest, WritesPngs) {
  const std::filesystem::path path = test::outputDir() / "chart_write.png";
  std::filesystem::remove(path);
  Chart chart = sineChart();
  chart.series.push_back(sine({1, 1, 1, 1}));  // default colour: the palette
  chart.series.back().name = "cos(t) dashed";
  chart.series.back().dashed = true;
  for (double& y : chart.series.back().y) y = std::sqrt(std::max(0.0, 1 - y * y));
  chart.y_label = "angle";
  chart.y_unit = "°";
  writeChartPng(chart, path);
  const Image image = readPng(path);
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.height, 600);
  writeChartPng(chart, test::outputDir() / "chart_write_small.png", 500, 300);
  EXPECT_EQ(readPng(test::outputDir() / "chart_write_small.png").width, 500);
}

TEST(ChartRendererTest, MissingFontIsAClearError) {
  try {
    FontAtlas font("/nonexistent/DejaVuSans.ttf");
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("install fonts-dejavu-core"), std::string::npos) << e.what();
  }
  const FontAtlas& font = FontAtlas::shared();
  EXPECT_GT(font.measureText("100.5"), font.measureText("1"));
  EXPECT_NEAR(font.measureText("°"), font.measureText("\xC2\xB0"), 0.0);
  EXPECT_GT(font.measureText("°"), 0.0f);
  EXPECT_EQ(decodeUtf8("a°²").size(), 3u);
}

}  // namespace
}  // namespace stewart::render
