#include "app/render/image.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "engine/core/error.hpp"
#include "render_test_support.hpp"
#include "tests/test_support.hpp"

namespace stewart::render {
namespace {

Image gradient(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 13);
      p[2] = static_cast<std::uint8_t>((x + y) * 3);
      p[3] = static_cast<std::uint8_t>(255 - x);
    }
  }
  return image;
}

TEST(ImageTest, PngRoundTripIsExact) {
  const Image image = gradient(37, 21);
  const auto path = test::outputDir() / "round_trip.png";
  writePng(image, path);
  EXPECT_TRUE(stewart::test::temporaryFilesIn(path.parent_path()).empty());
  const Image back = readPng(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgba, image.rgba);
}

TEST(ImageTest, ReadMissingFileThrowsNamingIt) {
  const auto path = test::outputDir() / "does_not_exist.png";
  std::filesystem::remove(path);
  try {
    readPng(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(ImageTest, ReadNonPngThrowsNamingIt) {
  const auto path = test::outputDir() / "not_a_png.png";
  std::ofstream(path) << "this is text, not a PNG\n";
  try {
    readPng(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(ImageTest, WriteIntoMissingFolderThrowsNamingFile) {
  const auto path = test::outputDir() / "no_such_folder" / "x.png";
  try {
    writePng(gradient(4, 4), path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(ImageTest, CompareIdenticalImages) {
  const Image image = gradient(20, 10);
  const ImageDiff diff = compareImages(image, image, 0);
  EXPECT_EQ(diff.fraction_differing, 0.0);
  EXPECT_EQ(diff.max_channel_difference, 0);
  EXPECT_EQ(diff.diff_image.width, 20);
  EXPECT_EQ(diff.diff_image.height, 10);
}

TEST(ImageTest, CompareOneChangedPixel) {
  const Image expected = gradient(20, 10);
  Image actual = expected;
  actual.pixel(3, 4)[1] = static_cast<std::uint8_t>(actual.pixel(3, 4)[1] + 10);
  actual.pixel(5, 6)[2] = static_cast<std::uint8_t>(actual.pixel(5, 6)[2] + 2);  // within tolerance
  const ImageDiff diff = compareImages(actual, expected, 2);
  EXPECT_DOUBLE_EQ(diff.fraction_differing, 1.0 / (20 * 10));
  EXPECT_EQ(diff.max_channel_difference, 10);
  const std::uint8_t* red = diff.diff_image.pixel(3, 4);
  EXPECT_EQ(red[0], 255);
  EXPECT_EQ(red[1], 0);
  EXPECT_EQ(red[2], 0);
  EXPECT_NE(diff.diff_image.pixel(5, 6)[1], 0);  // faded, not highlighted
}

TEST(ImageTest, CompareDifferentSizes) {
  const ImageDiff diff = compareImages(gradient(4, 4), gradient(5, 4), 0);
  EXPECT_EQ(diff.fraction_differing, 1.0);
  EXPECT_EQ(diff.max_channel_difference, 255);
}

}  // namespace
}  // namespace stewart::render
