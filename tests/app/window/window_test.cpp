// The GLFW window backend of the one renderer: under Xvfb (ctest runs this
// binary through xvfb-run) a window draws the same Scene as the offscreen
// OSMesa renderer, with the same SceneRenderer.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/render/image.hpp"
#include "app/render/offscreen_renderer.hpp"
#include "app/window/window_context.hpp"
#include "app/window/window_renderer.hpp"
#include "tests/app/render/render_test_support.hpp"

namespace stewart::window {
namespace {

constexpr int kW = 320, kH = 240;

bool haveDisplay() {
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* value = std::getenv(name);
    if (value != nullptr && value[0] != '\0') return true;
  }
  return false;
}

#define STEWART_REQUIRE_DISPLAY() \
  if (!haveDisplay()) GTEST_SKIP() << "SKIPPED: no display (set DISPLAY or run under xvfb-run)"

std::filesystem::path outputDir() {
  std::filesystem::path dir = std::filesystem::path(STEWART_TEST_OUTPUT_DIR) / "window";
  std::filesystem::create_directories(dir);
  return dir;
}

// The render tests' straight-on camera and light, plus a red box.
Scene redBoxScene() {
  Scene scene = render::test::straightOnScene();
  Shape box;
  box.kind = ShapeKind::Box;
  box.transform = Eigen::Isometry3d::Identity();
  box.size = Vec3::Ones();
  box.colour = {1, 0, 0, 1};
  scene.shapes.push_back(box);
  return scene;
}

// A few shapes and a polyline, so the comparison covers edges, shading and lines.
Scene busyScene() {
  Scene scene = redBoxScene();
  Shape sphere;
  sphere.kind = ShapeKind::Sphere;
  sphere.transform = Eigen::Translation3d(0.9, -0.3, 0.5) * Eigen::Isometry3d::Identity();
  sphere.size = Vec3::Constant(0.35);
  sphere.colour = {0.1f, 0.6f, 0.2f, 1};
  scene.shapes.push_back(sphere);
  Shape cylinder;
  cylinder.kind = ShapeKind::Cylinder;
  cylinder.transform = Eigen::Translation3d(-1.0, 0.2, -0.3) * Eigen::AngleAxisd(0.6, Vec3::UnitY());
  cylinder.size = Vec3(0.3, 0.3, 1.2);
  cylinder.colour = {0.2f, 0.3f, 0.9f, 1};
  scene.shapes.push_back(cylinder);
  Polyline line;
  line.points = {Vec3(-1.5, -0.6, -0.9), Vec3(1.5, -0.6, 0.9)};
  line.colour = {0, 0, 0, 1};
  line.width_px = 3.0f;
  scene.lines.push_back(line);
  return scene;
}

int byteOf(float c) {
  return static_cast<int>(c * 255.0f + 0.5f);
}

void expectBackground(const render::Image& image, int x, int y, const Scene& scene) {
  const std::uint8_t* p = image.pixel(x, y);
  EXPECT_NEAR(p[0], byteOf(scene.background.r), 2) << "pixel " << x << "," << y;
  EXPECT_NEAR(p[1], byteOf(scene.background.g), 2) << "pixel " << x << "," << y;
  EXPECT_NEAR(p[2], byteOf(scene.background.b), 2) << "pixel " << x << "," << y;
}

void expectRedCentre(const render::Image& image) {
  const std::uint8_t* centre = image.pixel(image.width / 2, image.height / 2);
  EXPECT_GT(centre[0], 150);
  EXPECT_LT(centre[1], 80);
  EXPECT_LT(centre[2], 80);
}

// The window and OffscreenRenderer images agree (same MSAA on both).
void expectSameImage(const render::Image& window_image, const render::Image& offscreen_image, const std::string& name,
                     double max_fraction) {
  const render::ImageDiff diff = render::compareImages(window_image, offscreen_image, 24);
  if (diff.fraction_differing > 0.0) {
    render::writePng(window_image, outputDir() / (name + "_window.png"));
    render::writePng(offscreen_image, outputDir() / (name + "_offscreen.png"));
    render::writePng(diff.diff_image, outputDir() / (name + "_diff.png"));
  }
  EXPECT_LT(diff.fraction_differing, max_fraction)
      << name << ": max channel difference " << diff.max_channel_difference;
}

TEST(WindowContextTest, CreatesA33CoreContextOfTheRequestedSize) {
  STEWART_REQUIRE_DISPLAY();
  WindowContext window(kW, kH, "window test");
  EXPECT_NE(window.handle(), nullptr);
  EXPECT_FALSE(window.shouldClose());
  const auto [width, height] = window.framebufferSize();
  EXPECT_EQ(width, kW);
  EXPECT_EQ(height, kH);
  const std::string version = window.glVersion();
  ASSERT_GE(version.size(), 3u) << version;
  const int major = version[0] - '0', minor = version[2] - '0';
  EXPECT_TRUE(major > 3 || (major == 3 && minor >= 3)) << version;
  EXPECT_NE(version.find("Core"), std::string::npos) << version;
  EXPECT_NE(WindowContext::getProcAddress("glDrawArrays"), nullptr);
  window.swapBuffers();
  window.pollEvents();
}

TEST(WindowSceneViewTest, RedBoxInTheCentre) {
  STEWART_REQUIRE_DISPLAY();
  WindowContext window(kW, kH, "window test");
  WindowSceneView view(window);
  const Scene scene = redBoxScene();
  view.draw(scene);
  const render::Image image = view.readBack();
  render::writePng(image, outputDir() / "red_box_window.png");
  ASSERT_EQ(image.width, kW);
  ASSERT_EQ(image.height, kH);
  expectRedCentre(image);
  for (auto [x, y] : {std::pair{0, 0}, {kW - 1, 0}, {0, kH - 1}, {kW - 1, kH - 1}}) {
    expectBackground(image, x, y, scene);
  }
  window.swapBuffers();
  window.pollEvents();
}

TEST(WindowSceneViewTest, RequestsMultisampling) {
  STEWART_REQUIRE_DISPLAY();
  WindowContext window(kW, kH, "window test");
  WindowSceneView view(window);
  // Xvfb's GLX offers 4x multisampled visuals with llvmpipe.
  EXPECT_EQ(view.samples(), 4);
}

// One renderer, two backends: the same Scene through the GLFW window and
// through OffscreenRenderer (OSMesa) gives the same picture, without MSAA on
// both.
TEST(WindowSceneViewTest, MatchesTheOffscreenRendererWithoutMsaa) {
  STEWART_REQUIRE_DISPLAY();
  WindowContext window(kW, kH, "window test");
  WindowSceneView view(window);
  view.setMultisample(false);
  render::OffscreenRenderer offscreen(kW, kH, 0);
  for (const auto& [name, scene] : {std::pair{std::string("red_box"), redBoxScene()}, {"busy", busyScene()}}) {
    view.draw(scene);
    const render::Image window_image = view.readBack();
    const render::Image offscreen_image = offscreen.render(scene);
    expectSameImage(window_image, offscreen_image, name + "_no_msaa", 0.01);
  }
}

// With 4x MSAA on both, the window system resolves the default framebuffer
// itself and differs from OffscreenRenderer's blit resolve on edge pixels
// only (measured: 1.0% of the busy frame beyond tolerance 24 under Xvfb).
TEST(WindowSceneViewTest, MatchesTheOffscreenRendererWithMsaaUpToEdges) {
  STEWART_REQUIRE_DISPLAY();
  WindowContext window(kW, kH, "window test");
  WindowSceneView view(window);
  ASSERT_EQ(view.samples(), 4);
  render::OffscreenRenderer offscreen(kW, kH, 4);
  ASSERT_EQ(offscreen.samples(), 4);
  const Scene scene = redBoxScene();
  view.draw(scene);
  expectSameImage(view.readBack(), offscreen.render(scene), "red_box_msaa", 0.01);
  const Scene busy = busyScene();
  view.draw(busy);
  expectSameImage(view.readBack(), offscreen.render(busy), "busy_msaa", 0.03);
}

// Offscreen, then the window, then offscreen again in one process and thread:
// each backend makes its own context current and draws into it.
TEST(WindowSceneViewTest, SwitchesBetweenOffscreenAndWindowContexts) {
  STEWART_REQUIRE_DISPLAY();
  const Scene red = redBoxScene();
  Scene dark = redBoxScene();  // the red box on a darker background
  dark.background = {0.2f, 0.2f, 0.25f, 1};

  render::OffscreenRenderer offscreen(kW, kH);
  const render::Image first = offscreen.render(red);
  SCOPED_TRACE("first offscreen frame");
  expectRedCentre(first);

  WindowContext window(kW, kH, "window test");
  WindowSceneView view(window);
  view.draw(dark);
  const render::Image window_image = view.readBack();
  SCOPED_TRACE("window frame");
  expectRedCentre(window_image);
  expectBackground(window_image, 0, 0, dark);
  window.swapBuffers();

  const render::Image second = offscreen.render(red);
  SCOPED_TRACE("second offscreen frame");
  expectRedCentre(second);
  expectBackground(second, 0, 0, red);
  EXPECT_EQ(render::compareImages(second, first, 0).fraction_differing, 0.0);

  // And back to the window: its image is unchanged by the offscreen frames.
  view.draw(dark);
  const render::Image window_again = view.readBack();
  expectBackground(window_again, 0, 0, dark);
  EXPECT_LT(render::compareImages(window_again, window_image, 0).fraction_differing, 1e-9);

  // A new offscreen renderer while the window exists also works.
  render::OffscreenRenderer another(kW, kH);
  EXPECT_EQ(render::compareImages(another.render(red), first, 0).fraction_differing, 0.0);
}

TEST(WindowContextTest, NoDisplayIsAClearError) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display != nullptr ? display : "";
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  const std::string saved_wayland = wayland != nullptr ? wayland : "";
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  try {
    WindowContext window(kW, kH, "no display");
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no display"), std::string::npos) << e.what();
  }
  if (display != nullptr) setenv("DISPLAY", saved.c_str(), 1);
  if (wayland != nullptr) setenv("WAYLAND_DISPLAY", saved_wayland.c_str(), 1);
}

}  // namespace
}  // namespace stewart::window
