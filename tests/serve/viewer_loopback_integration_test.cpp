// `rvinav serve` on a loopback socket over a generated run: the JSON an episode page reads, files with
// ranges, and the binary itself binding 127.0.0.1 by default.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <thread>

#include "core/image.h"
#include "core/json_io.h"
#include "sim/scene_model.h"
#include "task/metrics.h"
#include "task/path_colours.h"
#include "test_support.h"
#include "viewer_fixture.h"

namespace fs = std::filesystem;
using namespace rvinav;

TEST(ViewerLoopback, AnEpisodeCarriesItsMapPathsDecisionsAndSteps) {
  test::ServedViewer v(test::viewer_run());
  const std::string id = test::viewer_episode_id();
  const std::string r = test::http_get(v.port(), "/api/episode?dir=results/oracle-graph&split=train&tag=0&id=" + id);
  ASSERT_EQ(test::http_status(r), 200) << r.substr(0, 400);
  const Json ep = Json::parse(test::http_body(r));
  EXPECT_FALSE(ep["instruction"].get<std::string>().empty());
  EXPECT_GE(ep["map"]["rooms"].size(), 2u);
  EXPECT_GE(ep["map"]["objects"].size(), 1u);
  EXPECT_GE(ep["reference"].size(), 2u);
  ASSERT_EQ(ep["goals"].size(), 1u);
  // The paths' colours are those `rvinav show` and the videos draw with (one source: task/path_colours.h).
  EXPECT_EQ(ep["colours"], path_colours_json());
  EXPECT_EQ(ep["colours"]["reference"], "#2659d9");
  EXPECT_EQ(ep["colours"]["start"], "#1aa633");
  // One step record per action; the decisions they name are those of the decisions file, in order.
  const size_t actions = ep["path"].size() - 1;
  ASSERT_GE(actions, 1u);
  ASSERT_EQ(ep["steps"].size(), actions);
  std::vector<size_t> named;
  for (const Json& s : ep["steps"]) {
    EXPECT_TRUE(s["action"].is_number_integer());
    if (s.contains("decision")) named.push_back(s["decision"].get<size_t>());
  }
  ASSERT_FALSE(ep["decisions"].empty());
  ASSERT_EQ(named.size(), ep["decisions"].size());
  for (size_t i = 0; i < named.size(); ++i) EXPECT_EQ(named[i], i);
  // The path's poses are those of VLN-CE's predictions file (the same numbers, converted to planar).
  const Json preds = read_json((test::viewer_run() / "results" / "oracle-graph" / "predictions_train.json").string());
  ASSERT_EQ(preds[id].size(), ep["path"].size());
  EXPECT_NEAR(ep["path"][0]["x"].get<double>(), preds[id][0]["position"][0].get<double>(), 1e-9);
  EXPECT_NEAR(ep["path"][0]["y"].get<double>(), -preds[id][0]["position"][2].get<double>(), 1e-9);
  if (id != "2") EXPECT_FALSE(ep.contains("video"));  // none was written: none is shown
}

// An ISR checkpoint's steps carry the true and predicted ego maps as evaluated, and the episode names their
// classes' colours; the oracle's, which has no map head, neither.
TEST(ViewerLoopback, AnIsrEpisodeCarriesTheEgoMapsOfItsStepsAndTheirClasses) {
  test::ServedViewer v(test::viewer_run());
  const std::string id = test::viewer_episode_id("isr-tiny");
  const std::string r = test::http_get(v.port(), "/api/episode?dir=results/isr-tiny&split=train&tag=0&id=" + id);
  ASSERT_EQ(test::http_status(r), 200) << r.substr(0, 400);
  const Json ep = Json::parse(test::http_body(r));
  ASSERT_EQ(ep["steps"].size(), ep["path"].size() - 1);
  const Json recorded = read_json((test::viewer_run() / "results" / "isr-tiny" / "steps_train.json").string());
  for (size_t t = 0; t < ep["steps"].size(); ++t) {
    const Json& m = ep["steps"][t]["ego_map"];
    ASSERT_EQ(m["size"], 8) << t;  // the tiny preset's map head
    EXPECT_EQ(m["true"].size(), 64u);
    EXPECT_EQ(m["predicted"].size(), 64u);
    EXPECT_EQ(m, recorded[id][t]["ego_map"]) << t;
  }
  ASSERT_EQ(ep["ego_map_classes"].size(), 41u);
  EXPECT_EQ(ep["ego_map_classes"][0]["name"], "free");
  EXPECT_EQ(ep["ego_map_classes"][1]["name"], "wall");
  EXPECT_EQ(ep["ego_map_classes"][40]["name"], "misc");
  const std::string o = test::http_get(v.port(), "/api/episode?dir=results/oracle-graph&split=train&tag=0&id=" +
                                                     test::viewer_episode_id());
  const Json oracle = Json::parse(test::http_body(o));
  EXPECT_FALSE(oracle.contains("ego_map_classes"));
  for (const Json& s : oracle["steps"]) EXPECT_FALSE(s.contains("ego_map"));
}

// A step whose ego map is not whole is a damaged file: a 500 naming the field, not a page drawing half a map.
TEST(ViewerLoopback, ADamagedEgoMapIsA500NamingIt) {
  const fs::path root = test::scratch_dir("viewer_damaged_ego_map");
  fs::create_directories(root / "data" / "results");
  fs::create_symlink(test::viewer_run() / "scene_datasets", root / "data" / "scene_datasets");
  fs::create_symlink(test::viewer_run() / "datasets", root / "data" / "datasets");
  fs::copy(test::viewer_run() / "results" / "isr-tiny", root / "data" / "results" / "isr-tiny", fs::copy_options::recursive);
  const std::string id = test::viewer_episode_id("isr-tiny");
  const fs::path steps = root / "data" / "results" / "isr-tiny" / "steps_train.json";
  Json all = read_json(steps.string());
  all[id][0]["ego_map"]["true"] = Json::array({0, 1, 2});
  std::ofstream(steps) << all.dump();
  test::ServedViewer v(root / "data");
  const std::string r = test::http_get(v.port(), "/api/episode?dir=results/isr-tiny&split=train&tag=0&id=" + id);
  EXPECT_EQ(test::http_status(r), 500) << r.substr(0, 400);
  EXPECT_NE(test::http_body(r).find("steps.ego_map"), std::string::npos) << test::http_body(r);
}

TEST(ViewerLoopback, AnEpisodeWithAVideoLinksItAndTheVideoStreamsInRanges) {
  test::ServedViewer v(test::viewer_run());
  const std::string r = test::http_get(v.port(), "/api/episode?dir=results/oracle-graph&split=train&tag=0&id=2");
  ASSERT_EQ(test::http_status(r), 200) << r.substr(0, 400);
  const Json ep = Json::parse(test::http_body(r));
  ASSERT_TRUE(ep.contains("video")) << ep.dump().substr(0, 300);
  const std::string video = ep["video"].get<std::string>();
  EXPECT_EQ(video.rfind("results/oracle-graph/videos/episode_2_sr", 0), 0u) << video;
  const std::string bytes = test::read_text(test::viewer_run() / video);
  ASSERT_GT(bytes.size(), 1000u);
  const std::string part = test::http_get(v.port(), "/files/" + video, "Range: bytes=100-1099\r\n");
  ASSERT_EQ(test::http_status(part), 206);
  EXPECT_NE(part.find("Content-Type: video/mp4"), std::string::npos);
  EXPECT_EQ(test::http_body(part), bytes.substr(100, 1000));
}

TEST(ViewerLoopback, FilesComeInRangesAndImpossibleRangesAre416) {
  test::ServedViewer v(test::viewer_run());
  const fs::path file = test::viewer_run() / "results" / "oracle-graph" / "steps_train.json";
  const std::string whole = test::read_text(file);
  const std::string target = "/files/results/oracle-graph/steps_train.json";
  std::string r = test::http_get(v.port(), target);
  ASSERT_EQ(test::http_status(r), 200);
  EXPECT_EQ(test::http_body(r), whole);
  r = test::http_get(v.port(), target, "Range: bytes=2-11\r\n");
  ASSERT_EQ(test::http_status(r), 206) << r.substr(0, 300);
  EXPECT_EQ(test::http_body(r), whole.substr(2, 10));
  for (const std::string& bad : std::vector<std::string>{"bytes=99999999999-", "bytes=5-2", "bytes=abc", "bytes=-0",
                                "bytes=0-1,2-3,4-5,6-7,8-9,10-11,12-13,14-15,16-17",
                                "bytes=0-18446744073709551615000"})
    EXPECT_EQ(test::http_status(test::http_get(v.port(), target, "Range: " + bad + "\r\n")), 416) << bad;
  // A HEAD gets the headers only.
  r = test::http_exchange(v.port(), "HEAD " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(test::http_status(r), 200);
  EXPECT_TRUE(test::http_body(r).empty());
}

TEST(ViewerLoopback, TheBinaryServesOnLoopbackByDefault) {
  const fs::path out = test::scratch_dir("viewer_binary") / "out.txt";
  const pid_t pid = test::spawn({test::rvinav_binary(), "serve", "--data", test::viewer_run().string(), "--port", "0"}, {},
                                out.string());
  std::string line;
  for (int i = 0; i < 600 && line.find("http://") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    line = test::read_text(out);
  }
  ASSERT_NE(line.find("at http://127.0.0.1:"), std::string::npos) << line;
  const int port = std::atoi(line.c_str() + line.find("127.0.0.1:") + 10);
  const std::string r = test::http_get(port, "/api/index");
  EXPECT_EQ(test::http_status(r), 200) << r;
  EXPECT_NE(r.find("results/oracle-graph"), std::string::npos);
  ::kill(pid, SIGTERM);
  EXPECT_EQ(test::wait_exit_within(pid, 30), -SIGTERM);
  // A data folder that is not there: one line, exit 2.
  const pid_t bad = test::spawn({test::rvinav_binary(), "serve", "--data", "/nonexistent/rvinav", "--port", "0"}, {}, out.string());
  EXPECT_EQ(test::wait_exit_within(bad, 60), 2);
  EXPECT_NE(test::read_text(out).find("/nonexistent/rvinav: --data: not a folder"), std::string::npos) << test::read_text(out);
}

// VLN-CE users link data/scene_datasets/<set> to where the scans live: the episode page still reads the scene
// and the episodes through such links, while /files/ serves no byte from behind them.
TEST(ViewerLoopback, LinkedScenesAndDatasetsAreReadButNotServed) {
  const fs::path root = test::scratch_dir("viewer_linked");
  fs::create_directories(root / "data" / "results");
  fs::create_symlink(test::viewer_run() / "scene_datasets", root / "data" / "scene_datasets");
  fs::create_symlink(test::viewer_run() / "datasets", root / "data" / "datasets");
  fs::copy(test::viewer_run() / "results" / "oracle-graph", root / "data" / "results" / "oracle-graph", fs::copy_options::recursive);
  // The copied config names the episodes file under the original run; point it at the linked spelling (and
  // drop the path relative to --data that eval also writes, so the recorded absolute one is what is read).
  const fs::path cfg_path = root / "data" / "results" / "oracle-graph" / "config_eval_train.json";
  Json cfg = read_json(cfg_path.string());
  ASSERT_EQ(cfg["episodes_file_in_data"], "datasets/r2r_synth/train/train.json.gz");
  cfg.erase("episodes_file_in_data");
  cfg["episodes_file"] = (root / "data" / "datasets" / "r2r_synth" / "train" / "train.json.gz").string();
  std::ofstream(cfg_path) << cfg.dump();
  test::ServedViewer v(root / "data");
  const std::string id = test::viewer_episode_id();
  const std::string r = test::http_get(v.port(), "/api/episode?dir=results/oracle-graph&split=train&tag=0&id=" + id);
  ASSERT_EQ(test::http_status(r), 200) << r.substr(0, 400);
  EXPECT_GE(Json::parse(test::http_body(r))["map"]["rooms"].size(), 2u);
  EXPECT_EQ(test::http_status(test::http_get(v.port(), "/files/scene_datasets/synth/synth_000000/synth_000000.scene.json")), 404);
}

// The panorama at a step is rendered again at the recorded pose with the evaluation's camera: K views of
// the simulator's size side by side, straight ahead in the middle, the same pixels the renderer gives there.
TEST(ViewerLoopback, ThePanoramaAtAStepIsTheRenderersViewAtThatPose) {
  test::ServedViewer v(test::viewer_run());
  const std::string id = test::viewer_episode_id();
  const std::string q = "/api/view?dir=results/oracle-graph&split=train&tag=0&id=" + id;
  const std::string r = test::http_get(v.port(), q + "&step=3");
  ASSERT_EQ(test::http_status(r), 200) << r.substr(0, 300);
  const fs::path png = test::scratch_dir("viewer_view") / "v.png";
  std::ofstream(png, std::ios::binary) << test::http_body(r);
  const ImageU8 img = read_png(png.string());
  const Json cfg = read_json((test::viewer_run() / "results" / "oracle-graph" / "config_eval_train.json").string());
  const SimConfig sim = cfg["sim"].get<SimConfig>();
  ASSERT_EQ(sim.num_views, 4);
  EXPECT_EQ(img.width, sim.camera.width * sim.num_views);
  EXPECT_EQ(img.height, sim.camera.height);
  EXPECT_EQ(img.channels, 3);
  // The middle column (view 0, straight ahead) against the renderer at the predicted pose of step 3.
  const Json preds = read_json((test::viewer_run() / "results" / "oracle-graph" / "predictions_train.json").string());
  const Json& p3 = preds[id][3];
  const Json eps = read_json((test::viewer_run() / "datasets" / "r2r_synth" / "train" / "train.json.gz").string());
  std::string scene;
  for (const Json& e : eps["episodes"])
    if ((e["episode_id"].is_string() ? e["episode_id"].get<std::string>() : e["episode_id"].dump()) == id) scene = e["scene_id"];
  auto model = SceneModel::load((test::viewer_run() / "scene_datasets" / scene).string(), sim);
  RenderFlags flags;
  flags.semantic = false;
  Frame f;
  model->renderer().render({p3["position"][0], p3["position"][1], p3["position"][2]},
                           planar_heading_from_vlnce(p3["heading"].get<double>()), sim.camera, flags, f);
  const int x0 = sim.camera.width * (sim.num_views / 2);
  int equal = 0;
  for (int y = 0; y < sim.camera.height; ++y)
    for (int x = 0; x < sim.camera.width; ++x) equal += img.at(x0 + x, y, 0) == f.rgb.at(x, y, 0);
  EXPECT_EQ(equal, sim.camera.width * sim.camera.height);
  EXPECT_EQ(test::http_status(test::http_get(v.port(), q + "&step=3&kind=depth")), 200);
  EXPECT_EQ(test::http_status(test::http_get(v.port(), q + "&step=100000")), 416);
  EXPECT_EQ(test::http_status(test::http_get(v.port(), q + "&step=-1")), 400);
  EXPECT_EQ(test::http_status(test::http_get(v.port(), q + "&step=1e3")), 400);
  EXPECT_EQ(test::http_status(test::http_get(v.port(), q)), 400);
}
