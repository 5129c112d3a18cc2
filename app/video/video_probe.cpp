// Reading MP4 files back: probeVideo() and decodeFrameRgba().

#include <memory>

#include "app/video/mp4_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

#include "app/video/av_util.hpp"
#include "engine/core/error.hpp"

namespace stewart {

namespace fs = std::filesystem;
using video_detail::avErrorString;

namespace {

struct FormatCloser {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
struct CodecFreer {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameFreer {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFreer {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsFreer {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};
using FormatPtr = std::unique_ptr<AVFormatContext, FormatCloser>;
using CodecPtr = std::unique_ptr<AVCodecContext, CodecFreer>;
using FramePtr = std::unique_ptr<AVFrame, FrameFreer>;
using PacketPtr = std::unique_ptr<AVPacket, PacketFreer>;
using SwsPtr = std::unique_ptr<SwsContext, SwsFreer>;

[[noreturn]] void fail(const fs::path& path, const std::string& what, int err) {
  throw InputError("video file '" + path.string() + "': " + what + ": " + avErrorString(err));
}

// Opens `path` and finds its best video stream (index returned in `stream`).
FormatPtr openVideo(const fs::path& path, int& stream) {
  AVFormatContext* raw = nullptr;
  int ret = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (ret < 0) fail(path, "cannot open for reading", ret);
  FormatPtr format(raw);
  ret = avformat_find_stream_info(format.get(), nullptr);
  if (ret < 0) fail(path, "cannot read the stream information", ret);
  stream = av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream < 0) fail(path, "no video stream", stream);
  return format;
}

// The YUV->RGB coefficients of a decoded frame (BT.601 unless tagged otherwise).
int swsColorspace(AVColorSpace space) {
  switch (space) {
    case AVCOL_SPC_BT709:
      return SWS_CS_ITU709;
    case AVCOL_SPC_FCC:
      return SWS_CS_FCC;
    case AVCOL_SPC_SMPTE240M:
      return SWS_CS_SMPTE240M;
    case AVCOL_SPC_BT2020_NCL:
    case AVCOL_SPC_BT2020_CL:
      return SWS_CS_BT2020;
    default:
      return SWS_CS_DEFAULT;
  }
}

std::vector<std::uint8_t> toRgba(const fs::path& path, const AVFrame& frame) {
  const auto src_format = static_cast<AVPixelFormat>(frame.format);
  SwsPtr sws(sws_getContext(frame.width, frame.height, src_format, frame.width, frame.height, AV_PIX_FMT_RGBA,
                            SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr, nullptr));
  if (!sws) fail(path, "cannot convert the decoded frame to RGBA", AVERROR(EINVAL));
  const int* coefficients = sws_getCoefficients(swsColorspace(frame.colorspace));
  const int src_range = frame.color_range == AVCOL_RANGE_JPEG ? 1 : 0;
  sws_setColorspaceDetails(sws.get(), coefficients, src_range, coefficients, 1, 0, 1 << 16, 1 << 16);
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(frame.width) * frame.height * 4);
  std::uint8_t* const dst[1] = {rgba.data()};
  const int dst_stride[1] = {frame.width * 4};
  sws_scale(sws.get(), frame.data, frame.linesize, 0, frame.height, dst, dst_stride);
  return rgba;
}

}  // namespace

VideoInfo probeVideo(const fs::path& path) {
  int index = -1;
  FormatPtr format = openVideo(path, index);
  const AVStream* stream = format->streams[index];
  const AVCodecParameters* par = stream->codecpar;

  VideoInfo info;
  info.codec_name = avcodec_get_name(par->codec_id);
  info.width = par->width;
  info.height = par->height;
  AVRational rate = stream->avg_frame_rate;
  if (rate.num <= 0 || rate.den <= 0) rate = stream->r_frame_rate;
  if (rate.num > 0 && rate.den > 0) info.fps = av_q2d(rate);

  PacketPtr packet(av_packet_alloc());
  if (!packet) fail(path, "cannot allocate a packet", AVERROR(ENOMEM));
  for (;;) {
    const int ret = av_read_frame(format.get(), packet.get());
    if (ret == AVERROR_EOF) break;
    if (ret < 0) fail(path, "cannot read packets", ret);
    if (packet->stream_index == index) ++info.frame_count;
    av_packet_unref(packet.get());
  }

  if (stream->duration > 0 && stream->duration != AV_NOPTS_VALUE) {
    info.duration_s = static_cast<double>(stream->duration) * av_q2d(stream->time_base);
  } else if (format->duration > 0 && format->duration != AV_NOPTS_VALUE) {
    info.duration_s = static_cast<double>(format->duration) / AV_TIME_BASE;
  } else if (info.fps > 0.0) {
    info.duration_s = info.frame_count / info.fps;
  }
  return info;
}

std::vector<std::uint8_t> decodeFrameRgba(const fs::path& path, int index, int& width, int& height) {
  if (index < 0) {
    throw InputError("video file '" + path.string() + "': frame index " + std::to_string(index) +
                     " is invalid; expected >= 0");
  }
  int stream_index = -1;
  FormatPtr format = openVideo(path, stream_index);
  const AVCodecParameters* par = format->streams[stream_index]->codecpar;
  const AVCodec* codec = avcodec_find_decoder(par->codec_id);
  if (codec == nullptr) {
    throw InputError("video file '" + path.string() + "': no decoder for codec " + avcodec_get_name(par->codec_id));
  }
  CodecPtr decoder(avcodec_alloc_context3(codec));
  if (!decoder) fail(path, "cannot allocate the decoder", AVERROR(ENOMEM));
  int ret = avcodec_parameters_to_context(decoder.get(), par);
  if (ret < 0) fail(path, "cannot set up the decoder", ret);
  ret = avcodec_open2(decoder.get(), codec, nullptr);
  if (ret < 0) fail(path, std::string("cannot open the decoder ") + codec->name, ret);

  PacketPtr packet(av_packet_alloc());
  FramePtr frame(av_frame_alloc());
  if (!packet || !frame) fail(path, "cannot allocate decoding buffers", AVERROR(ENOMEM));

  int decoded = 0;
  bool draining = false;
  for (;;) {
    // Hand out every frame the decoder has ready.
    for (;;) {
      ret = avcodec_receive_frame(decoder.get(), frame.get());
      if (ret == AVERROR(EAGAIN)) break;
      if (ret == AVERROR_EOF) {
        throw InputError("video file '" + path.string() + "': frame index " + std::to_string(index) +
                         " is out of range; the file holds " + std::to_string(decoded) + " frames");
      }
      if (ret < 0) fail(path, "decoding failed", ret);
      if (decoded++ == index) {
        width = frame->width;
        height = frame->height;
        return toRgba(path, *frame);
      }
      av_frame_unref(frame.get());
    }
    if (draining) fail(path, "the decoder stalled while draining", AVERROR_BUG);
    // Feed the next packet of the video stream (or enter draining mode at the end).
    for (;;) {
      ret = av_read_frame(format.get(), packet.get());
      if (ret == AVERROR_EOF) {
        draining = true;
        ret = avcodec_send_packet(decoder.get(), nullptr);
        break;
      }
      if (ret < 0) fail(path, "cannot read packets", ret);
      if (packet->stream_index != stream_index) {
        av_packet_unref(packet.get());
        continue;
      }
      ret = avcodec_send_packet(decoder.get(), packet.get());
      av_packet_unref(packet.get());
      break;
    }
    if (ret < 0 && ret != AVERROR_EOF) fail(path, "decoding failed", ret);
  }
}

}  // namespace stewart
