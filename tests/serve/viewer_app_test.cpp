// The viewer's request handling without a socket (serve/viewer_app.h): routes, refusals, what is listed.
#include "serve/viewer_app.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/json_io.h"
#include "task/metrics.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace rvinav;

namespace {

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// data/ with one evaluation (written by the real writers) and one training log; secrets beside data/.
struct Tree {
  fs::path root = test::scratch_dir("viewer_app");
  fs::path data = root / "data";
  Tree() {
    EpisodeMetrics a;
    a.episode_id = "7";
    a.success = 1;
    a.spl = 0.8;
    EpisodeMetrics b;
    b.episode_id = "12";
    b.success = 0;
    b.spl = 0;
    write_episode_stats((data / "results" / "run_a" / "stats_ep_ckpt_3_val_unseen.json").string(), {a, b});
    write_stats((data / "results" / "run_a" / "stats_ckpt_3_val_unseen.json").string(), aggregate_metrics({a, b}));
    write_text(data / "checkpoints" / "bc" / "train_log.jsonl",
               R"({"type": "train", "step": 1, "epoch": 0, "stage": 1, "loss": {"total": 2.0, "action": 1.5}})" "\n"
               R"({"type": "train", "step": 2, "epoch": 0, "stage": 1, "loss": {"total": 1.0, "action": 0.5}})" "\n"
               R"({"type": "val", "step": 2, "epoch": 0, "stage": 1, "split": "val_unseen", "episodes": 2, "metrics": {"success": 0.5}})" "\n");
    write_text(data / "figures" / "plot.png", "\x89PNG fake bytes are enough for a path test");
    write_text(data / "notes.sh", "#!/bin/sh");  // a type the viewer does not serve
    write_text(root / "secret.txt", "secret");
    write_text(root / "data2" / "secret.png", "secret");
    fs::create_symlink(root / "secret.txt", data / "figures" / "link_out.png");
    fs::create_symlink(root / "data2", data / "sibling");
    write_text(root / "reports" / "ablation.md", "# ablation\n\n| run | SR |\n|---|---|\n| full | 11.4 |\n");
  }
};

HttpResponse get(const ViewerApp& app, const std::string& path, std::map<std::string, std::string> query = {}) {
  HttpRequest r;
  r.path = path;
  r.query = std::move(query);
  return app.handle(r);
}

}  // namespace

TEST(ViewerApp, ServesThePageAndListsRunsEvaluationsAndReports) {
  Tree t;
  ViewerApp app(ViewerData(t.data.string(), (t.root / "reports").string()));
  HttpResponse page = get(app, "/");
  ASSERT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("<script src=\"app.js\">"), std::string::npos);
  EXPECT_NE(get(app, "/app.js").body.find("pageEpisode"), std::string::npos);
  EXPECT_EQ(get(app, "/app.css").status, 200);

  HttpResponse idx = get(app, "/api/index");
  ASSERT_EQ(idx.status, 200) << idx.body;
  const Json j = Json::parse(idx.body);
  ASSERT_EQ(j["evaluations"].size(), 1u) << j.dump();
  EXPECT_EQ(j["evaluations"][0]["dir"], "results/run_a");
  EXPECT_EQ(j["evaluations"][0]["split"], "val_unseen");
  EXPECT_EQ(j["evaluations"][0]["tag"], "3");
  EXPECT_DOUBLE_EQ(j["evaluations"][0]["success"].get<double>(), 0.5);
  EXPECT_EQ(j["evaluations"][0]["steps"], false);
  ASSERT_EQ(j["training"].size(), 1u);
  EXPECT_EQ(j["training"][0]["dir"], "checkpoints/bc");
  ASSERT_EQ(j["reports"].size(), 1u);
  EXPECT_EQ(j["reports"][0]["path"], "ablation.md");
  // Links out of the tree are not followed while listing either.
  EXPECT_EQ(idx.body.find("secret"), std::string::npos);

  HttpResponse curves = get(app, "/api/curves", {{"dir", "checkpoints/bc"}});
  ASSERT_EQ(curves.status, 200) << curves.body;
  const Json c = Json::parse(curves.body);
  ASSERT_EQ(c["train"].size(), 2u);
  EXPECT_DOUBLE_EQ(c["train"][1]["loss"]["action"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(c["val"][0]["metrics"]["success"].get<double>(), 0.5);

  HttpResponse ev = get(app, "/api/evaluation", {{"dir", "results/run_a"}, {"split", "val_unseen"}, {"tag", "3"}});
  ASSERT_EQ(ev.status, 200) << ev.body;
  const Json e = Json::parse(ev.body);
  ASSERT_EQ(e["episodes"].size(), 2u);
  EXPECT_DOUBLE_EQ(e["aggregate"]["spl"].get<double>(), 0.4);

  HttpResponse rep = get(app, "/api/report", {{"path", "ablation.md"}});
  ASSERT_EQ(rep.status, 200);
  EXPECT_NE(rep.body.find("| full | 11.4 |"), std::string::npos);
}

TEST(ViewerApp, ServesOnlyFilesUnderTheDataFolder) {
  Tree t;
  ViewerApp app(ViewerData(t.data.string(), (t.root / "reports").string()));
  HttpResponse ok = get(app, "/files/figures/plot.png");
  ASSERT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(ok.content_type, "image/png");
  EXPECT_EQ(ok.file, fs::canonical(t.data / "figures" / "plot.png").string());
  // The HTTP library hands the app decoded paths: "%2e%2e" arrives as "..".
  for (const std::string& bad : std::vector<std::string>{"/files/../secret.txt", "/files/figures/../../secret.txt", "/files//etc/passwd",
                                "/files/" + (t.root / "secret.txt").string(), "/files/figures/link_out.png",
                                "/files/sibling/secret.png", "/files/", "/files/figures", "/files/missing.png",
                                "/files/./../secret.txt"}) {
    HttpResponse r = get(app, bad);
    EXPECT_GE(r.status, 400) << bad;
    EXPECT_LT(r.status, 500) << bad << ": " << r.body;
    EXPECT_TRUE(r.file.empty()) << bad;
  }
  EXPECT_EQ(get(app, "/files/notes.sh").status, 403);
  EXPECT_EQ(get(app, std::string("/files/figures/plot.png\0.txt", 29)).status, 400);
  EXPECT_EQ(get(app, "/files/" + std::string(5000, 'a')).status, 414);
  EXPECT_EQ(get(app, "/nothing").status, 404);
  HttpRequest post;
  post.method = "POST";
  post.path = "/api/index";
  EXPECT_EQ(app.handle(post).status, 405);
  // Parameters: missing, traversing, or not one plain name.
  EXPECT_EQ(get(app, "/api/curves").status, 400);
  EXPECT_EQ(get(app, "/api/curves", {{"dir", "../"}}).status, 404);
  EXPECT_EQ(get(app, "/api/curves", {{"dir", "/etc"}}).status, 404);
  EXPECT_EQ(get(app, "/api/evaluation", {{"dir", "results/run_a"}, {"split", "../x"}, {"tag", "3"}}).status, 400);
  EXPECT_EQ(get(app, "/api/evaluation", {{"dir", "results/run_a"}, {"split", "val_unseen"}, {"tag", "9"}}).status, 404);
  EXPECT_EQ(get(app, "/api/episode", {{"dir", "results/run_a"}, {"split", "val_unseen"}, {"tag", "3"}, {"id", "99"}}).status,
            404);
  EXPECT_EQ(get(app, "/api/report", {{"path", "../secret.txt"}}).status, 400);
  EXPECT_EQ(get(app, "/api/report", {{"path", "../data/x.md"}}).status, 404);
  // No reports folder given: none are served.
  ViewerApp plain(ViewerData(t.data.string()));
  EXPECT_EQ(get(plain, "/api/report", {{"path", "ablation.md"}}).status, 404);
}

TEST(ViewerApp, AMalformedDataFileIsA500NamingIt) {
  Tree t;
  write_text(t.data / "checkpoints" / "bc" / "train_log.jsonl", "{\"type\": \"train\", \"step\": \"x\"}\n");
  ViewerApp app(ViewerData(t.data.string()));
  HttpResponse r = get(app, "/api/curves", {{"dir", "checkpoints/bc"}});
  EXPECT_EQ(r.status, 500);
  EXPECT_NE(r.body.find("checkpoints/bc/train_log.jsonl: line 1: step"), std::string::npos) << r.body;
  EXPECT_NE(test::error_of([&] { ViewerData(( t.root / "nope").string()); }).find("--data"), std::string::npos);
}

// Found by the http_request fuzz harness's seed /api/index over build-fuzz/serve_data/: the index read an
// evaluation's aggregate (stats_ckpt_<tag>_<split>.json) through a link out of the data folder and showed its
// numbers; whether steps / decisions files existed was asked through links too.
TEST(ViewerApp, TheIndexReadsNothingThroughALinkOutOfTheDataFolder) {
  Tree t;
  const fs::path run = t.data / "results" / "run_b";
  fs::create_directories(run);
  fs::copy_file(t.data / "results" / "run_a" / "stats_ep_ckpt_3_val_unseen.json", run / "stats_ep_ckpt_3_val_unseen.json");
  write_text(t.root / "outside" / "stats.json", R"({"num_episodes": 4, "success": 0.918273645, "spl": 0.5})");
  write_text(t.root / "outside" / "steps.json", "{}");
  fs::create_symlink(t.root / "outside" / "stats.json", run / "stats_ckpt_3_val_unseen.json");
  fs::create_symlink(t.root / "outside" / "steps.json", run / "steps_val_unseen.json");
  fs::create_symlink(t.root / "outside" / "steps.json", run / "decisions_val_unseen.json");
  ViewerApp app(ViewerData(t.data.string()));
  HttpResponse idx = get(app, "/api/index");
  ASSERT_EQ(idx.status, 200) << idx.body;
  EXPECT_EQ(idx.body.find("0.918273645"), std::string::npos) << idx.body;
  const Json j = Json::parse(idx.body);
  ASSERT_EQ(j["evaluations"].size(), 2u) << j.dump();
  const Json& b = j["evaluations"][1];
  EXPECT_EQ(b["dir"], "results/run_b");
  EXPECT_FALSE(b.contains("success")) << b.dump();
  EXPECT_FALSE(b.contains("num_episodes")) << b.dump();
  EXPECT_EQ(b["steps"], false);
  EXPECT_EQ(b["decisions"], false);
  // The evaluation inside the folder still shows its aggregate.
  EXPECT_DOUBLE_EQ(j["evaluations"][0]["success"].get<double>(), 0.5);
}
