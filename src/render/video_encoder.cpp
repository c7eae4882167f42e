#include "render/video_encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"

namespace rvinav {

namespace {

std::string av_message(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace

struct VideoEncoder::Impl {
  std::string path, tmp;
  int width = 0, height = 0;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  int64_t pts = 0;
  int frames = 0;
  bool finished = false;

  [[noreturn]] void fail_with(const std::string& what, int code) {
    fail(path, "", "video", what + (code < 0 ? ": " + av_message(code) : std::string()));
  }
  void check(int code, const std::string& what) {
    if (code < 0) fail_with(what, code);
  }
  // Sends one frame (null: flush) and writes every packet that comes out.
  void encode(AVFrame* f) {
    check(avcodec_send_frame(codec, f), "encoding a frame");
    for (;;) {
      const int r = avcodec_receive_packet(codec, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      check(r, "encoding a frame");
      packet->duration = 1;  // one frame interval, in the codec's time base
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, packet), "writing a packet");
    }
  }
  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
    if (!finished && !tmp.empty()) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
    }
  }
};

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, const VideoOptions& o)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.width = width;
  m.height = height;
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    fail(path, "", "video", "frame size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive and even");
  std::error_code ec;
  if (std::filesystem::path(path).has_parent_path()) std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  m.tmp = temp_sibling(path);
  // libx264 prints its whole option banner at libav's info level for every video it opens, which buried
  // `eval --video`'s own lines; failures come back as return codes and are reported through fail().
  av_log_set_level(AV_LOG_ERROR);
  // The container is named, not guessed from the temporary name's extension.
  m.check(avformat_alloc_output_context2(&m.format, nullptr, "mp4", m.tmp.c_str()), "MP4 muxer");
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (!h264) m.fail_with("this libavcodec has no libx264 H.264 encoder", 0);
  m.stream = avformat_new_stream(m.format, nullptr);
  m.codec = avcodec_alloc_context3(h264);
  if (!m.stream || !m.codec) m.fail_with("out of memory", 0);
  m.codec->width = width;
  m.codec->height = height;
  m.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  m.codec->time_base = AVRational{1, o.fps};
  m.codec->framerate = AVRational{o.fps, 1};
  m.codec->gop_size = 4 * o.fps;
  // No B-frames: the MP4 then needs no edit list for a decode delay, and every frame counts in players and
  // in ffprobe's count (with them, the last frame's duration was lost and ffprobe counted one short).
  m.codec->max_b_frames = 0;
  m.codec->thread_count = o.threads;
  if (m.format->oformat->flags & AVFMT_GLOBALHEADER) m.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(m.codec->priv_data, "preset", o.preset.c_str(), 0);
  av_opt_set(m.codec->priv_data, "crf", std::to_string(o.crf).c_str(), 0);
  m.check(avcodec_open2(m.codec, h264, nullptr), "opening the H.264 encoder");
  m.check(avcodec_parameters_from_context(m.stream->codecpar, m.codec), "stream parameters");
  m.stream->time_base = m.codec->time_base;
  m.check(avio_open(&m.format->pb, m.tmp.c_str(), AVIO_FLAG_WRITE), "opening " + m.tmp);
  m.check(avformat_write_header(m.format, nullptr), "writing the MP4 header");
  m.frame = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (!m.frame || !m.packet) m.fail_with("out of memory", 0);
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = width;
  m.frame->height = height;
  m.check(av_frame_get_buffer(m.frame, 0), "frame buffer");
  m.sws = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr,
                         nullptr);
  if (!m.sws) m.fail_with("RGB to YUV conversion", 0);
}

VideoEncoder::~VideoEncoder() = default;

int VideoEncoder::frames() const { return impl_->frames; }

void VideoEncoder::add(const ImageU8& rgb, int repeat) {
  Impl& m = *impl_;
  if (m.finished) fail(m.path, "", "video", "frame added after finish()");
  if (rgb.width != m.width || rgb.height != m.height || rgb.channels != 3)
    fail(m.path, "frame " + std::to_string(m.frames), "video",
         "frame is " + std::to_string(rgb.width) + "x" + std::to_string(rgb.height) + "x" + std::to_string(rgb.channels) +
             ", the video " + std::to_string(m.width) + "x" + std::to_string(m.height) + "x3");
  m.check(av_frame_make_writable(m.frame), "frame buffer");
  const uint8_t* src[1] = {rgb.data.data()};
  const int stride[1] = {3 * rgb.width};
  sws_scale(m.sws, src, stride, 0, m.height, m.frame->data, m.frame->linesize);
  for (int i = 0; i < repeat; ++i) {
    m.frame->pts = m.pts++;
    m.encode(m.frame);
    ++m.frames;
  }
}

void VideoEncoder::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.encode(nullptr);
  m.check(av_write_trailer(m.format), "writing the MP4 trailer");
  avio_closep(&m.format->pb);
  std::error_code ec;
  std::filesystem::rename(m.tmp, m.path, ec);
  if (ec) fail(m.path, "", "video", "cannot rename " + m.tmp + " into place: " + ec.message());
  m.finished = true;
}

}  // namespace rvinav
