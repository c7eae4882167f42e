// MP4 writing through libavcodec (render/video_encoder.h): the frames and size ffprobe reads back, the
// pixels a decoder gets, and nothing left behind under the final name when a video is not finished.
#include "render/video_encoder.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace rvinav;

namespace {

// "codec,width,height,frames" as ffprobe counts them by decoding.
std::string probe(const fs::path& f) {
  return test::command_output("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                              "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" + f.string() + "'");
}

}  // namespace

TEST(VideoEncoder, WritesH264FramesThatFfprobeCountsAndADecoderReadsBack) {
  ASSERT_EQ(std::system("command -v ffprobe > /dev/null"), 0) << "ffprobe is missing (scripts/setup.sh installs ffmpeg)";
  const fs::path dir = test::scratch_dir("video_encoder");
  const fs::path f = dir / "v.mp4";
  {
    VideoEncoder v(f.string(), 64, 48);
    for (int i = 0; i < 7; ++i) {
      ImageU8 img(64, 48, 3, 0);
      for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) img.at(x, y, 0) = static_cast<uint8_t>(x < 32 ? 200 : 20);  // red left half
      v.add(img, i == 6 ? 4 : 1);
    }
    EXPECT_FALSE(fs::exists(f));  // not before finish()
    v.finish();
    EXPECT_EQ(v.frames(), 10);
  }
  EXPECT_EQ(probe(f), "h264,64,48,10");
  // The last frame decoded as raw RGB: red on the left, dark on the right (lossy, so with a tolerance).
  const fs::path raw = dir / "last.rgb";
  test::command_output("ffmpeg -v error -sseof -0.1 -i '" + f.string() + "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -y '" + raw.string() + "'");
  const std::string px = test::read_text(raw);
  ASSERT_EQ(px.size(), 64u * 48u * 3u);
  auto red = [&](int x, int y) { return static_cast<unsigned char>(px[(static_cast<size_t>(y) * 64 + x) * 3]); };
  EXPECT_NEAR(red(8, 24), 200, 25);
  EXPECT_NEAR(red(56, 24), 20, 25);
}

TEST(VideoEncoder, RefusesOddSizesAndWrongFramesAndLeavesNothingUnfinished) {
  const fs::path dir = test::scratch_dir("video_encoder_bad");
  EXPECT_NE(test::error_of([&] { VideoEncoder((dir / "odd.mp4").string(), 63, 48); }).find("not positive and even"),
            std::string::npos);
  {
    VideoEncoder v((dir / "a.mp4").string(), 64, 48);
    const std::string e = test::error_of([&] { v.add(ImageU8(32, 48, 3)); });
    EXPECT_NE(e.find("a.mp4: frame 0: video: frame is 32x48x3, the video 64x48x3"), std::string::npos) << e;
    v.add(ImageU8(64, 48, 3));
  }  // never finished
  EXPECT_TRUE(fs::is_empty(dir)) << "an unfinished video left a file";
}
