#pragma once
// H.264 MP4 output of rendered RGBA frames, and read-back helpers, through
// FFmpeg's libraries (libavformat, libavcodec, libswscale). No FFmpeg header
// leaks out of this one.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace stewart {

struct VideoOptions {
  int fps = 30;                   // frames per second, > 0
  int crf = 20;                   // constant rate factor (quality), 0 (lossless) .. 51 (worst)
  std::string preset = "medium";  // x264 speed preset: ultrafast .. veryslow
};

// Writes an H.264 (yuv420p, BT.709 limited range) MP4 file. The file is written
// to a temporary file beside `path`, unique per process and video
// (engine/core/output_file.hpp AtomicFile), and renamed over `path` by
// finish(), so an interrupted render never leaves a broken file under the final
// name. `path` must be a new name or a regular file (InputError otherwise).
// Not copyable; movable.
class Mp4Writer {
 public:
  // width and height must be even and >= 16, else InputError naming them.
  // Throws InputError naming the file for I/O errors, for bad options, and a
  // clear message if no H.264 encoder is available.
  Mp4Writer(const std::filesystem::path& path, int width, int height, const VideoOptions& options = {});
  ~Mp4Writer();  // without finish(): removes the temporary file
  Mp4Writer(Mp4Writer&&) noexcept;
  Mp4Writer& operator=(Mp4Writer&&) noexcept;
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // One frame, RGBA8, rows top-down, stride width*4. std::logic_error after finish().
  void addFrame(const std::uint8_t* rgba);
  // Flushes the encoder, writes the trailer, renames the temporary file to the
  // final path. Returns the number of frames written. A second call returns
  // the same count and does nothing.
  int finish();
  int framesWritten() const;

  int width() const;
  int height() const;
  const std::filesystem::path& path() const;
  // Name of the encoder in use, e.g. "libx264".
  std::string encoderName() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What a video file holds, read back with libavformat.
struct VideoInfo {
  std::string codec_name;  // e.g. "h264"
  int width = 0;
  int height = 0;
  double fps = 0.0;     // average frame rate
  int frame_count = 0;  // video packets demuxed
  double duration_s = 0.0;
};

// InputError naming the file if it cannot be read or holds no video stream.
VideoInfo probeVideo(const std::filesystem::path& path);

// Decodes frame `index` (0-based, presentation order) to RGBA8, rows top-down,
// stride width*4; sets width and height. InputError naming the file if it cannot
// be read, or naming the index if the file has fewer frames.
std::vector<std::uint8_t> decodeFrameRgba(const std::filesystem::path& path, int index, int& width, int& height);

}  // namespace stewart
