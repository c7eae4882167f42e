// `rvinav eval --video` (issue 25): one MP4 per chosen val_unseen episode, named with its id, SR and SPL,
// holding one frame per recorded pose (+ the held end) whose first frame shows the renderer's forward
// view at the start; ffprobe reads it back. Bad selections name the flag.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/json_io.h"
#include "sim/scene_model.h"
#include "task/episode_video.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace rvinav;

namespace {

int run_rvinav(const std::string& args, const fs::path& log) {
  const std::string cmd = test::rvinav_binary() + " --log-level warn " + args + " > " + log.string() + " 2>&1";
  return std::system(cmd.c_str());
}


}  // namespace

TEST(EpisodeVideo, EvalWritesOneMp4PerChosenEpisodeWithAFramePerPose) {
  ASSERT_EQ(std::system("command -v ffprobe > /dev/null"), 0) << "ffprobe is missing (scripts/setup.sh installs ffmpeg)";
  const fs::path root = test::scratch_dir("episode_video");
  const std::string R = root.string();
  const fs::path log = root / "log.txt";
  ASSERT_EQ(run_rvinav("scenes generate --out " + R + "/scene_datasets/synth --count 3 --seed 0", log), 0) << test::read_text(log);
  ASSERT_EQ(run_rvinav("--set episodes.min_geodesic=4 --set episodes.max_geodesic=8 episodes generate --scenes " + R +
                           "/scene_datasets/synth --out " + R + "/datasets/r2r_synth --per-scene 4",
                       log),
            0)
      << test::read_text(log);
  const std::string videos = R + "/results/oracle-graph/videos";
  ASSERT_EQ(run_rvinav("--set sim.num_views=4 eval --data " + R + " --agent oracle-graph --split val_unseen --episodes 3 --video " +
                           videos + " --video-episodes 2",
                       log),
            0)
      << test::read_text(log);
  const Json cfg = read_json(R + "/results/oracle-graph/config_eval_val_unseen.json");
  const Json stats = read_json(R + "/results/oracle-graph/stats_ep_ckpt_0_val_unseen.json");
  const Json preds = read_json(R + "/results/oracle-graph/predictions_val_unseen.json");
  ASSERT_EQ(cfg["videos"]["files"].size(), 2u) << cfg.dump();
  EXPECT_TRUE(fs::exists(R + "/results/oracle-graph/steps_val_unseen.json"));  // --video records the steps
  const EpisodeVideoOptions defaults;
  for (const auto& [id, name] : cfg["videos"]["files"].items()) {
    EpisodeMetrics m;
    m.success = stats[id]["success"].get<double>();
    m.spl = stats[id]["spl"].get<double>();
    EXPECT_EQ(name.get<std::string>(), episode_video_name(id, m));
    EXPECT_EQ(name.get<std::string>().rfind("episode_" + id + "_sr", 0), 0u);
    const fs::path f = fs::path(videos) / name.get<std::string>();
    const std::string probe = test::command_output("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                  "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" + f.string() + "'");
    int w = 0, h = 0, frames = 0;
    char codec[32] = {0};
    ASSERT_EQ(std::sscanf(probe.c_str(), "%31[^,],%d,%d,%d", codec, &w, &h, &frames), 4) << probe;
    EXPECT_STREQ(codec, "h264");
    EXPECT_EQ(frames, static_cast<int>(preds[id].size()) + defaults.hold_last) << id;
    EXPECT_GE(w, defaults.view_size * 2);
    EXPECT_GE(h, defaults.view_size * 2);
    EXPECT_EQ(w % 2 + h % 2, 0);

    // The first frame's top-left view is the forward RGB view at the start pose, as the renderer draws it.
    const fs::path raw = root / ("first_" + id + ".rgb");
    test::command_output("ffmpeg -v error -i '" + f.string() + "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -y '" + raw.string() + "'");
    const std::string px = test::read_text(raw);
    ASSERT_EQ(px.size(), static_cast<size_t>(w) * h * 3);
    const Json eps = read_json(R + "/datasets/r2r_synth/val_unseen/val_unseen.json.gz");
    std::string scene_id;
    for (const Json& e : eps["episodes"])
      if (e["episode_id"].dump() == id || (e["episode_id"].is_string() && e["episode_id"].get<std::string>() == id))
        scene_id = e["scene_id"].get<std::string>();
    ASSERT_FALSE(scene_id.empty());
    SimConfig sim;
    sim.num_views = 4;
    auto model = SceneModel::load(R + "/scene_datasets/" + scene_id, sim);
    CameraSpec cam = sim.camera;
    cam.width = cam.height = defaults.view_size;
    RenderFlags flags;
    flags.semantic = false;
    Frame view;
    const Json& p0 = preds[id][0];
    model->renderer().render({p0["position"][0], p0["position"][1], p0["position"][2]},
                             planar_heading_from_vlnce(p0["heading"].get<double>()), cam, flags, view);
    double diff = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x)
        for (int k = 0; k < 3; ++k)
          diff += std::abs(static_cast<int>(static_cast<unsigned char>(px[(static_cast<size_t>(y) * w + x) * 3 + k])) -
                           static_cast<int>(view.rgb.at(x, y, k)));
    EXPECT_LT(diff / (cam.width * cam.height * 3), 8.0) << "the first frame is not the start view";
  }

  // An id the evaluation would not run is an error naming the flag, before anything is evaluated or written.
  EXPECT_NE(run_rvinav("--set sim.num_views=4 eval --data " + R + " --agent oracle-graph --split val_unseen --episodes 3 --run bad "
                           "--video " + R + "/bad_videos --video-ids nope",
                       log),
            0);
  EXPECT_NE(test::read_text(log).find("--video-ids: episode nope: not among the evaluated episodes"), std::string::npos)
      << test::read_text(log);
  EXPECT_FALSE(fs::exists(R + "/bad_videos"));
  EXPECT_FALSE(fs::exists(R + "/results/bad"));
}
