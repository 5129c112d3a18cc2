#pragma once
// Internal helpers shared by the FFmpeg-backed sources of stewart_video.

extern "C" {
#include <libavutil/error.h>
}

#include <string>

namespace stewart::video_detail {

inline std::string avErrorString(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  if (av_strerror(err, buf, sizeof buf) < 0) return "error " + std::to_string(err);
  return buf;
}

}  // namespace stewart::video_detail
