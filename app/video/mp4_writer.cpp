#include "app/video/mp4_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "app/video/av_util.hpp"
#include "engine/core/error.hpp"
#include "engine/core/output_file.hpp"

namespace stewart {

namespace fs = std::filesystem;
using video_detail::avErrorString;

struct Mp4Writer::Impl {
  fs::path final_path;
  std::unique_ptr<AtomicFile> file;  // the temporary file the video streams into
  fs::path temp_path;
  int width = 0;
  int height = 0;
  VideoOptions options;
  const AVCodec* codec = nullptr;
  AVFormatContext* format = nullptr;
  AVCodecContext* encoder = nullptr;
  AVStream* stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  bool file_open = false;  // temp file exists and is open (avio)
  bool header_written = false;
  bool finished = false;
  int frames = 0;

  ~Impl() { discard(); }

  // Frees everything; removes the temporary file unless finish() renamed it.
  void discard() noexcept {
    sws_freeContext(sws);
    sws = nullptr;
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&encoder);
    if (format != nullptr) {
      if (file_open) avio_closep(&format->pb);
      avformat_free_context(format);
      format = nullptr;
    }
    file_open = false;
    file.reset();  // removes the temporary file unless finish() committed it
  }

  [[noreturn]] void fail(const std::string& what, int err) const {
    throw InputError("video file '" + final_path.string() + "': " + what + ": " + avErrorString(err));
  }

  // Moves every packet the encoder has ready into the muxer.
  void drainEncoder() {
    for (;;) {
      const int ret = avcodec_receive_packet(encoder, packet);
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return;
      if (ret < 0) fail("encoding failed", ret);
      av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      const int wret = av_interleaved_write_frame(format, packet);  // takes ownership of the packet data
      if (wret < 0) fail("cannot write to '" + temp_path.string() + "'", wret);
    }
  }
};

namespace {

// FFmpeg and x264 print informational lines (encoder settings, "moving the moov
// atom") to stderr; a batch tool should print only what went wrong. Set once;
// STEWART_FFMPEG_LOG=1 keeps FFmpeg's own level for debugging.
void quietFfmpegLogging() {
  static const bool once = [] {
    const char* keep = std::getenv("STEWART_FFMPEG_LOG");
    if (keep == nullptr || std::string(keep) != "1") av_log_set_level(AV_LOG_ERROR);
    return true;
  }();
  (void)once;
}

const AVCodec* findH264Encoder() {
  if (const AVCodec* codec = avcodec_find_encoder_by_name("libx264")) return codec;
  return avcodec_find_encoder(AV_CODEC_ID_H264);
}

}  // namespace

Mp4Writer::Mp4Writer(const fs::path& path, int width, int height, const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  quietFfmpegLogging();
  Impl& m = *impl_;
  m.final_path = path;
  m.width = width;
  m.height = height;
  m.options = options;

  if (width < 16 || height < 16 || width % 2 != 0 || height % 2 != 0) {
    throw InputError("video file '" + path.string() + "': frame size " + std::to_string(width) + "x" +
                     std::to_string(height) + " is invalid; width and height must be even and >= 16");
  }
  if (options.fps <= 0 || options.fps > 1000) {
    throw InputError("video file '" + path.string() + "': fps " + std::to_string(options.fps) +
                     " is invalid; expected 1..1000");
  }
  if (options.crf < 0 || options.crf > 51) {
    throw InputError("video file '" + path.string() + "': crf " + std::to_string(options.crf) +
                     " is invalid; expected 0..51");
  }

  m.codec = findH264Encoder();
  if (m.codec == nullptr) {
    throw InputError(
        "no H.264 encoder available in this FFmpeg build (neither libx264 nor another encoder for "
        "AV_CODEC_ID_H264); install an FFmpeg with libx264 (Debian: libavcodec59 with libx264)");
  }

  m.file = std::make_unique<AtomicFile>(path);  // checks the target; unique per process and write
  m.temp_path = m.file->temporaryPath();

  int ret = avformat_alloc_output_context2(&m.format, nullptr, "mp4", m.temp_path.c_str());
  if (ret < 0 || m.format == nullptr) m.fail("cannot create the MP4 muxer", ret);

  m.encoder = avcodec_alloc_context3(m.codec);
  if (m.encoder == nullptr) m.fail("cannot allocate the encoder", AVERROR(ENOMEM));
  AVCodecContext* enc = m.encoder;
  enc->width = width;
  enc->height = height;
  enc->pix_fmt = AV_PIX_FMT_YUV420P;
  enc->time_base = AVRational{1, options.fps};
  enc->framerate = AVRational{options.fps, 1};
  enc->sample_aspect_ratio = AVRational{1, 1};
  enc->gop_size = options.fps * 2;
  enc->color_range = AVCOL_RANGE_MPEG;
  enc->colorspace = AVCOL_SPC_BT709;
  enc->color_primaries = AVCOL_PRI_BT709;
  enc->color_trc = AVCOL_TRC_BT709;
  enc->thread_count = 0;  // automatic
  if (m.format->oformat->flags & AVFMT_GLOBALHEADER) enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

  AVDictionary* codec_opts = nullptr;
  if (std::string(m.codec->name) == "libx264") {
    av_dict_set(&codec_opts, "preset", options.preset.c_str(), 0);
    av_dict_set(&codec_opts, "crf", std::to_string(options.crf).c_str(), 0);
    av_dict_set(&codec_opts, "x264-params", "log=1", 0);  // x264 warnings and errors only, no stats
  } else {
    // Other H.264 encoders know neither x264 presets nor CRF: aim at a bitrate
    // that gives a comparable quality (about 0.1 bit per pixel at CRF 20).
    const double bits_per_pixel = 0.1 * std::pow(2.0, (20 - options.crf) / 6.0);
    enc->bit_rate = static_cast<std::int64_t>(bits_per_pixel * width * height * options.fps);
  }
  ret = avcodec_open2(enc, m.codec, &codec_opts);
  av_dict_free(&codec_opts);
  if (ret < 0) {
    m.fail(std::string("cannot open the H.264 encoder ") + m.codec->name + " (preset '" + options.preset + "', crf " +
               std::to_string(options.crf) + ")",
           ret);
  }

  m.stream = avformat_new_stream(m.format, nullptr);
  if (m.stream == nullptr) m.fail("cannot create the video stream", AVERROR(ENOMEM));
  m.stream->time_base = enc->time_base;
  m.stream->avg_frame_rate = enc->framerate;
  m.stream->r_frame_rate = enc->framerate;
  ret = avcodec_parameters_from_context(m.stream->codecpar, enc);
  if (ret < 0) m.fail("cannot set the stream parameters", ret);

  m.frame = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (m.frame == nullptr || m.packet == nullptr) m.fail("cannot allocate frame buffers", AVERROR(ENOMEM));
  m.frame->format = enc->pix_fmt;
  m.frame->width = width;
  m.frame->height = height;
  m.frame->color_range = enc->color_range;
  m.frame->colorspace = enc->colorspace;
  m.frame->color_primaries = enc->color_primaries;
  m.frame->color_trc = enc->color_trc;
  ret = av_frame_get_buffer(m.frame, 0);
  if (ret < 0) m.fail("cannot allocate frame buffers", ret);

  m.sws = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P,
                         SWS_BICUBIC | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
  if (m.sws == nullptr) m.fail("cannot create the RGBA to YUV converter", AVERROR(EINVAL));
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  // RGBA input is full range; the output is BT.709 limited ("TV") range.
  sws_setColorspaceDetails(m.sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);

  ret = avio_open(&m.format->pb, m.temp_path.c_str(), AVIO_FLAG_WRITE);
  if (ret < 0) {
    throw InputError("video file '" + path.string() + "': cannot open '" + m.temp_path.string() +
                     "' for writing: " + avErrorString(ret));
  }
  m.file_open = true;

  AVDictionary* mux_opts = nullptr;
  av_dict_set(&mux_opts, "movflags", "+faststart", 0);
  ret = avformat_write_header(m.format, &mux_opts);
  av_dict_free(&mux_opts);
  if (ret < 0) m.fail("cannot write the MP4 header to '" + m.temp_path.string() + "'", ret);
  m.header_written = true;
}

Mp4Writer::~Mp4Writer() = default;
Mp4Writer::Mp4Writer(Mp4Writer&&) noexcept = default;
Mp4Writer& Mp4Writer::operator=(Mp4Writer&&) noexcept = default;

void Mp4Writer::addFrame(const std::uint8_t* rgba) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("Mp4Writer::addFrame called after finish()");
  int ret = av_frame_make_writable(m.frame);  // the encoder may still hold a reference to the last frame
  if (ret < 0) m.fail("cannot allocate a frame", ret);
  const std::uint8_t* const src[1] = {rgba};
  const int src_stride[1] = {m.width * 4};
  sws_scale(m.sws, src, src_stride, 0, m.height, m.frame->data, m.frame->linesize);
  m.frame->pts = m.frames;
  ret = avcodec_send_frame(m.encoder, m.frame);
  if (ret < 0) m.fail("encoding frame " + std::to_string(m.frames) + " failed", ret);
  ++m.frames;
  m.drainEncoder();
}

int Mp4Writer::finish() {
  Impl& m = *impl_;
  if (m.finished) return m.frames;
  int ret = avcodec_send_frame(m.encoder, nullptr);  // enter draining mode
  if (ret < 0) m.fail("flushing the encoder failed", ret);
  m.drainEncoder();
  ret = av_write_trailer(m.format);
  if (ret < 0) m.fail("cannot write the MP4 trailer to '" + m.temp_path.string() + "'", ret);
  ret = avio_closep(&m.format->pb);
  m.file_open = false;
  if (ret < 0) m.fail("cannot close '" + m.temp_path.string() + "'", ret);
  m.file->commit();
  m.finished = true;
  const int frames = m.frames;
  m.discard();
  return frames;
}

int Mp4Writer::framesWritten() const {
  return impl_->frames;
}
int Mp4Writer::width() const {
  return impl_->width;
}
int Mp4Writer::height() const {
  return impl_->height;
}
const fs::path& Mp4Writer::path() const {
  return impl_->final_path;
}
std::string Mp4Writer::encoderName() const {
  return impl_->codec != nullptr ? impl_->codec->name : "";
}

}  // namespace stewart
