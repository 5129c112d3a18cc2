#include "app/render/offscreen_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "app/render/scene_renderer.hpp"
#include "engine/core/error.hpp"
#include "render_test_support.hpp"

namespace stewart::render {
namespace {

using test::byteOf;

constexpr int kW = 320, kH = 240;

Shape box(const Vec3& centre, const Vec3& size, Rgba colour) {
  Shape s;
  s.kind = ShapeKind::Box;
  s.transform = Eigen::Translation3d(centre) * Eigen::Isometry3d::Identity();
  s.size = size;
  s.colour = colour;
  return s;
}

Shape sphere(const Vec3& centre, double radius, Rgba colour) {
  Shape s = box(centre, Vec3::Constant(radius), colour);
  s.kind = ShapeKind::Sphere;
  return s;
}

void expectPixelNear(const Image& image, int x, int y, const Rgba& c, int tolerance) {
  const std::uint8_t* p = image.pixel(x, y);
  EXPECT_NEAR(p[0], byteOf(c.r), tolerance) << "pixel " << x << "," << y;
  EXPECT_NEAR(p[1], byteOf(c.g), tolerance) << "pixel " << x << "," << y;
  EXPECT_NEAR(p[2], byteOf(c.b), tolerance) << "pixel " << x << "," << y;
}

TEST(OffscreenRendererTest, RedBoxInTheCentre) {
  Scene scene = test::straightOnScene();
  scene.shapes.push_back(box(Vec3::Zero(), Vec3::Ones(), {1, 0, 0, 1}));
  OffscreenRenderer renderer(kW, kH);
  EXPECT_EQ(renderer.samples(), 4);
  const Image image = renderer.render(scene);
  test::save(image, "red_box");
  ASSERT_EQ(image.width, kW);
  ASSERT_EQ(image.height, kH);
  ASSERT_EQ(image.rgba.size(), static_cast<std::size_t>(kW) * kH * 4);
  const std::uint8_t* centre = image.pixel(kW / 2, kH / 2);
  EXPECT_GT(centre[0], 150);
  EXPECT_LT(centre[1], 80);
  EXPECT_LT(centre[2], 80);
  EXPECT_EQ(centre[3], 255);
  for (auto [x, y] : {std::pair{0, 0}, {kW - 1, 0}, {0, kH - 1}, {kW - 1, kH - 1}}) {
    expectPixelNear(image, x, y, scene.background, 2);
  }
  // The box (1 m at 3.5 m from the camera) spans about 0.5 / (3.5 tan 0.35) of the half height.
  const double half_px = 0.5 / (3.5 * std::tan(0.35)) * (kH / 2.0);
  EXPECT_GT(image.pixel(kW / 2, kH / 2 - static_cast<int>(half_px) + 3)[0], 150);
  expectPixelNear(image, kW / 2, kH / 2 - static_cast<int>(half_px) - 3, scene.background, 2);
}

TEST(OffscreenRendererTest, UpperFaceIsUpInTheImage) {
  // A green box above a red one: rows are top-down.
  Scene scene = test::straightOnScene();
  scene.shapes.push_back(box(Vec3(0, 0, 0.6), Vec3::Constant(0.5), {0, 1, 0, 1}));
  scene.shapes.push_back(box(Vec3(0, 0, -0.6), Vec3::Constant(0.5), {1, 0, 0, 1}));
  OffscreenRenderer renderer(kW, kH);
  const Image image = renderer.render(scene);
  EXPECT_GT(image.pixel(kW / 2, kH / 4)[1], 150);
  EXPECT_LT(image.pixel(kW / 2, kH / 4)[0], 80);
  EXPECT_GT(image.pixel(kW / 2, 3 * kH / 4)[0], 150);
  EXPECT_LT(image.pixel(kW / 2, 3 * kH / 4)[1], 80);
}

TEST(OffscreenRendererTest, NearSphereHidesFarBoxInEitherOrder) {
  for (bool sphere_first : {true, false}) {
    Scene scene = test::straightOnScene();
    const Shape near_sphere = sphere(Vec3(0, -1, 0), 0.5, {0, 0, 1, 1});
    const Shape far_box = box(Vec3(0, 1, 0), Vec3::Constant(2), {0, 1, 0, 1});
    if (sphere_first) {
      scene.shapes = {near_sphere, far_box};
    } else {
      scene.shapes = {far_box, near_sphere};
    }
    OffscreenRenderer renderer(kW, kH);
    const Image image = renderer.render(scene);
    test::save(image, sphere_first ? "depth_sphere_first" : "depth_box_first");
    const std::uint8_t* p = image.pixel(kW / 2, kH / 2);
    EXPECT_GT(p[2], 150) << "sphere first: " << sphere_first;
    EXPECT_GT(p[2], p[1] + 80) << "sphere first: " << sphere_first;
    // Beside the sphere, the box is green.
    const std::uint8_t* q = image.pixel(kW / 2 + 70, kH / 2);
    EXPECT_GT(q[1], 150);
    EXPECT_LT(q[2], 80);
  }
}

TEST(OffscreenRendererTest, PolylineHasItsWidthInPixels) {
  for (float width : {5.0f, 2.0f}) {
    Scene scene = test::straightOnScene();
    Polyline line;
    line.points = {Vec3(-1, 0, 0), Vec3(1, 0, 0)};
    line.colour = {0, 0, 0, 1};
    line.width_px = width;
    scene.lines.push_back(line);
    OffscreenRenderer renderer(kW, kH);
    const Image image = renderer.render(scene);
    test::save(image, "polyline_" + std::to_string(static_cast<int>(width)) + "px");
    const double background = byteOf(scene.background.g);
    for (int x : {kW / 2, kW / 2 + 40, kW / 2 - 40}) {
      double coverage = 0;
      int touched = 0;
      int darkest_y = -1;
      double darkest = 0;
      for (int y = 0; y < kH; ++y) {
        const double c = (background - image.pixel(x, y)[1]) / background;
        coverage += c;
        if (c > 0.05) ++touched;
        if (c > darkest) darkest = c, darkest_y = y;
      }
      EXPECT_NEAR(coverage, width, 0.5) << "width " << width << " column " << x;
      EXPECT_LE(touched, static_cast<int>(width) + 2) << "width " << width;
      EXPECT_GE(touched, static_cast<int>(width)) << "width " << width;
      EXPECT_NEAR(darkest_y, kH / 2, 3);
    }
    // The line ends near x = +-1 m: far outside it nothing is drawn.
    expectPixelNear(image, 5, kH / 2, scene.background, 2);
  }
}

TEST(OffscreenRendererTest, LineOnASurfaceIsVisible) {
  Scene scene = test::straightOnScene();
  scene.shapes.push_back(box(Vec3::Zero(), Vec3(2, 1, 2), {1, 1, 1, 1}));
  Polyline line;
  line.points = {Vec3(-0.8, -0.5, 0), Vec3(0.8, -0.5, 0)};  // on the front face
  line.colour = {0, 0, 1, 1};
  line.width_px = 3;
  scene.lines.push_back(line);
  OffscreenRenderer renderer(kW, kH);
  const Image image = renderer.render(scene);
  const std::uint8_t* p = image.pixel(kW / 2, kH / 2);
  EXPECT_LT(p[0], 60);
  EXPECT_GT(p[2], 200);
}

int countIntermediate(const Image& image, const Rgba& background) {
  // Pixels strictly between a flat red shape and the background in green.
  const int bg = byteOf(background.g);
  int count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const int g = image.pixel(x, y)[1];
      if (g > 20 && g < bg - 20) ++count;
    }
  }
  return count;
}

TEST(OffscreenRendererTest, EdgesAreAntialiased) {
  Scene scene = test::straightOnScene();
  scene.lighting.ambient = 1.0f;  // flat colour: every pixel is red, background or a mix
  Shape s = box(Vec3::Zero(), Vec3::Ones(), {1, 0, 0, 1});
  s.transform.rotate(Eigen::AngleAxisd(0.4, Vec3::UnitY()));  // slanted edges in the image
  scene.shapes.push_back(s);

  OffscreenRenderer msaa(kW, kH, 4);
  const Image smooth = msaa.render(scene);
  test::save(smooth, "msaa_4x");
  OffscreenRenderer aliased(kW, kH, 1);
  EXPECT_EQ(aliased.samples(), 0);
  const Image jagged = aliased.render(scene);
  test::save(jagged, "msaa_off");

  // Four slanted edges of ~140 px each: with 4 samples most edge pixels are mixes.
  EXPECT_GT(countIntermediate(smooth, scene.background), 200);
  EXPECT_EQ(countIntermediate(jagged, scene.background), 0);
  expectPixelNear(smooth, kW / 2, kH / 2, {1, 0, 0, 1}, 1);
}

TEST(OffscreenRendererTest, TransparentShapeBlendsOverLaterOpaqueOne) {
  Scene scene = test::straightOnScene();
  scene.background = {0, 0, 0, 1};
  scene.lighting.ambient = 1.0f;
  // Listed first, but drawn after the opaque box behind it.
  scene.shapes.push_back(box(Vec3(0, -1, 0), Vec3::Constant(0.6), {1, 0, 0, 0.5f}));
  scene.shapes.push_back(box(Vec3(0, 1, 0), Vec3::Constant(2), {0, 1, 0, 1}));
  OffscreenRenderer renderer(kW, kH);
  const Image image = renderer.render(scene);
  test::save(image, "transparent");
  const std::uint8_t* p = image.pixel(kW / 2, kH / 2);
  EXPECT_NEAR(p[0], 128, 3);
  EXPECT_NEAR(p[1], 128, 3);
  EXPECT_EQ(p[3], 255);
}

TEST(OffscreenRendererTest, CylinderAlongLocalZ) {
  // A cylinder of radius 0.2 and length 2 along world z (identity): tall and thin.
  Scene scene = test::straightOnScene();
  scene.lighting.ambient = 1.0f;
  Shape c;
  c.kind = ShapeKind::Cylinder;
  c.size = Vec3(0.2, 0.2, 2.0);
  c.colour = {1, 0, 0, 1};
  scene.shapes.push_back(c);
  OffscreenRenderer renderer(kW, kH);
  const Image image = renderer.render(scene);
  test::save(image, "cylinder");
  const double px_per_m = (kH / 2.0) / (4.0 * std::tan(0.35));  // at the axis distance
  // Inside the length at the top, outside the radius at the side.
  expectPixelNear(image, kW / 2, kH / 2 - static_cast<int>(0.8 * px_per_m), {1, 0, 0, 1}, 2);
  expectPixelNear(image, kW / 2 + static_cast<int>(0.35 * px_per_m), kH / 2, scene.background, 2);
  expectPixelNear(image, kW / 2 + static_cast<int>(0.12 * px_per_m), kH / 2, {1, 0, 0, 1}, 2);
}

TEST(OffscreenRendererTest, InvalidSizesThrowInputErrorNamingThem) {
  for (auto [w, h] : {std::pair{0, 720}, {1280, 8}, {9000, 100}, {-5, 100}}) {
    try {
      OffscreenRenderer renderer(w, h);
      FAIL() << "expected InputError for " << w << "x" << h;
    } catch (const InputError& e) {
      const std::string text = std::to_string(w) + "x" + std::to_string(h);
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }
}

TEST(SceneMatricesTest, NormalMatrixIsInverseTransposeUnderNonUniformScale) {
  Shape s;
  s.kind = ShapeKind::Sphere;
  s.size = Vec3(2.0, 0.5, 1.0);
  s.transform = Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.7, Vec3(1, 2, 0.5).normalized());
  const Eigen::Matrix4f m = modelMatrix(s);
  const Eigen::Matrix3f n = normalMatrix(s);
  // On the unit sphere at u with tangent t, the world normal must be perpendicular
  // to the world tangent M t.
  const Eigen::Vector3f u = Eigen::Vector3f(1, 1, 1).normalized();
  const Eigen::Vector3f t = Eigen::Vector3f(1, -1, 0).normalized();
  const Eigen::Vector3f world_normal = (n * u).normalized();
  const Eigen::Vector3f world_tangent = (m.block<3, 3>(0, 0) * t).normalized();
  EXPECT_NEAR(world_normal.dot(world_tangent), 0.0f, 1e-5f);
  // The plain model matrix would not do.
  EXPECT_GT(std::abs((m.block<3, 3>(0, 0) * u).normalized().dot(world_tangent)), 0.1f);
  // The surface point sits where the model matrix puts it.
  EXPECT_NEAR((m * u.homogeneous()).head<3>().x(), (s.transform * (s.size.cwiseProduct(u.cast<double>()))).x(), 1e-5);
}

Scene fiftyShapeScene() {
  Scene scene;
  scene.camera.eye = Vec3(3, -3, 2);
  for (int i = 0; i < 50; ++i) {
    Shape s;
    s.kind = static_cast<ShapeKind>(i % 3);
    const double a = 2 * 3.14159265 * i / 50.0;
    s.transform = Eigen::Translation3d(1.2 * std::cos(a), 1.2 * std::sin(a), 0.3 * std::sin(3 * a)) *
                  Eigen::AngleAxisd(a, Vec3::UnitZ());
    s.size = s.kind == ShapeKind::Cylinder ? Vec3(0.05, 0.05, 0.6) : Vec3(0.15, 0.1, 0.2);
    s.colour = {static_cast<float>(0.5 + 0.5 * std::cos(a)), static_cast<float>(0.5 + 0.5 * std::sin(a)), 0.6f,
                i % 10 == 0 ? 0.5f : 1.0f};
    scene.shapes.push_back(s);
  }
  Polyline grid;
  grid.width_px = 1.5f;
  grid.colour = {0.6f, 0.6f, 0.6f, 1};
  for (int i = -5; i <= 5; ++i) {
    Polyline l = grid;
    l.points = {Vec3(i * 0.4, -2, -0.5), Vec3(i * 0.4, 2, -0.5)};
    scene.lines.push_back(l);
    l.points = {Vec3(-2, i * 0.4, -0.5), Vec3(2, i * 0.4, -0.5)};
    scene.lines.push_back(l);
  }
  return scene;
}

// Fifty shapes at 720p with and without MSAA draw the same picture up to the
// edges. Not timed (tests never time: the frame time is BM_Render8DofFrame1280x720's,
// in stewart_render_bench, with msaa 4 and 1).
TEST(OffscreenRendererTest, FiftyShapesAt720pWithAndWithoutMsaa) {
  const Scene scene = fiftyShapeScene();
  OffscreenRenderer renderer(1280, 720);
  const Image image = renderer.render(scene);
  test::save(image, "fifty_shapes_1280x720");
  const Image single = OffscreenRenderer(1280, 720, 1).render(scene);
  test::save(single, "fifty_shapes_1280x720_no_msaa");
  // Something was drawn: not every pixel is background.
  const Image empty = OffscreenRenderer(1280, 720).render(Scene{});
  EXPECT_GT(compareImages(image, empty, 2).fraction_differing, 0.05);
  EXPECT_GT(compareImages(single, empty, 2).fraction_differing, 0.05);
  // Multisampling changes edges only: a few percent of the pixels, not the shapes.
  const double edges = compareImages(single, image, 24).fraction_differing;
  EXPECT_GT(edges, 0.0);
  EXPECT_LT(edges, 0.05);
}

}  // namespace
}  // namespace stewart::render
