#pragma once
// MP4 video from RGB frames (`rvinav eval --video`): H.264 through Debian's libavcodec (its libx264
// encoder, yuv420p, so every player opens it) in an MP4 container by libavformat. libav* never leave
// video_encoder.cpp. The file is written to a temporary sibling and renamed into place by finish(), so
// an interrupted evaluation leaves no half-written video under the final name.
#include <memory>
#include <string>

#include "core/image.h"

namespace rvinav {

struct VideoOptions {
  int fps = 10;
  int crf = 23;                       // x264 quality (0 lossless … 51); 23 is its default
  std::string preset = "veryfast";   // x264 speed/size trade-off
  int threads = 1;                    // encoder threads (1: leave the cores to the evaluation)
};

class VideoEncoder {
 public:
  // width and height: positive and even (yuv420p halves the chroma). Error naming `path` when the encoder
  // is missing or the file cannot be opened.
  VideoEncoder(const std::string& path, int width, int height, const VideoOptions& options = {});
  ~VideoEncoder();  // without finish(): the temporary file is removed
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // One RGB frame (3 channels, the encoder's size), shown for `repeat` frame intervals.
  void add(const ImageU8& rgb, int repeat = 1);
  // Flushes the encoder, writes the trailer and renames the file into place.
  void finish();
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rvinav
