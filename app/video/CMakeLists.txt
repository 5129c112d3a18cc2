# MP4 (H.264) output through FFmpeg's libraries. FFmpeg stays PRIVATE: the
# public header mp4_writer.hpp does not include any FFmpeg header.
pkg_check_modules(STEWART_FFMPEG REQUIRED IMPORTED_TARGET
  libavcodec libavformat libswscale libavutil)

add_library(stewart_video STATIC
  mp4_writer.cpp
  mp4_writer.hpp
  video_probe.cpp)
target_include_directories(stewart_video PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stewart_video
  PUBLIC stewart_engine
  PRIVATE PkgConfig::STEWART_FFMPEG)
