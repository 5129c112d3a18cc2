#pragma once
// RGBA8 images (top-down rows), PNG files and image comparison for golden tests.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace stewart::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, rows top-down

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}

  std::uint8_t* pixel(int x, int y) { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
  const std::uint8_t* pixel(int x, int y) const { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
};

// Writes an 8-bit RGBA PNG atomically (engine/core/output_file.hpp). Throws
// stewart::InputError naming the file on failure, or if the image's buffer
// does not hold width * height * 4 bytes.
void writePng(const Image& image, const std::filesystem::path& path);

// Reads any PNG as 8-bit RGBA. Throws stewart::InputError naming the file.
Image readPng(const std::filesystem::path& path);

struct ImageDiff {
  double fraction_differing = 0.0;  // differing pixels / all pixels
  int max_channel_difference = 0;   // over all pixels and channels (RGBA)
  Image diff_image;                 // faded copy of `actual`, differing pixels in red
};

// A pixel differs if any channel differs by more than channel_tolerance.
// Images of different sizes: fraction 1, max difference 255, a red diff image
// of the actual size.
ImageDiff compareImages(const Image& actual, const Image& expected, int channel_tolerance);

}  // namespace stewart::render
