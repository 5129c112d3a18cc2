#include "app/render/image.hpp"

#include <png.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

#include "engine/core/error.hpp"
#include "engine/core/output_file.hpp"

namespace stewart::render {

void writePng(const Image& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    throw InputError("writing " + path.string() + ": invalid image " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) +
                     " bytes, expected width * height * 4");
  }
  AtomicFile file(path);
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  if (!png_image_write_to_file(&png, file.temporaryPath().c_str(), 0, image.rgba.data(), image.width * 4, nullptr)) {
    std::string message = png.message;
    png_image_free(&png);
    throw InputError("could not write PNG " + path.string() + ": " + message);
  }
  file.commit();
}

Image readPng(const std::filesystem::path& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    std::string message = png.message;
    png_image_free(&png);
    std::error_code ignored;
    if (!std::filesystem::exists(path, ignored)) message = "no such file";
    throw InputError("could not read PNG " + path.string() + ": " + message);
  }
  png.format = PNG_FORMAT_RGBA;
  if (png.width == 0 || png.height == 0 || png.width > 65535 || png.height > 65535) {
    png_image_free(&png);
    throw InputError("could not read PNG " + path.string() + ": unsupported size " + std::to_string(png.width) + "x" +
                     std::to_string(png.height));
  }
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), image.width * 4, nullptr)) {
    std::string message = png.message;
    png_image_free(&png);
    throw InputError("could not read PNG " + path.string() + ": " + message);
  }
  return image;
}

ImageDiff compareImages(const Image& actual, const Image& expected, int channel_tolerance) {
  ImageDiff result;
  result.diff_image = Image(actual.width, actual.height);
  if (actual.width != expected.width || actual.height != expected.height ||
      actual.rgba.size() != expected.rgba.size()) {
    result.fraction_differing = 1.0;
    result.max_channel_difference = 255;
    for (std::size_t i = 0; i + 3 < result.diff_image.rgba.size(); i += 4) {
      result.diff_image.rgba[i] = 255;
      result.diff_image.rgba[i + 3] = 255;
    }
    return result;
  }
  const std::size_t pixels = static_cast<std::size_t>(actual.width) * actual.height;
  std::size_t differing = 0;
  int max_difference = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    const std::uint8_t* a = actual.rgba.data() + p * 4;
    const std::uint8_t* e = expected.rgba.data() + p * 4;
    std::uint8_t* d = result.diff_image.rgba.data() + p * 4;
    int pixel_max = 0;
    for (int c = 0; c < 4; ++c) pixel_max = std::max(pixel_max, std::abs(int(a[c]) - int(e[c])));
    max_difference = std::max(max_difference, pixel_max);
    if (pixel_max > channel_tolerance) {
      ++differing;
      d[0] = 255;
      d[1] = 0;
      d[2] = 0;
    } else {
      for (int c = 0; c < 3; ++c) d[c] = static_cast<std::uint8_t>((a[c] + 3 * 255) / 4);
    }
    d[3] = 255;
  }
  result.fraction_differing = pixels == 0 ? 0.0 : static_cast<double>(differing) / static_cast<double>(pixels);
  result.max_channel_difference = max_difference;
  return result;
}

}  // namespace stewart::render
