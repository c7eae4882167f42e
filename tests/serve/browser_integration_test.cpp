// The viewer in a real browser (issue 25): headless Chromium (Debian's `chromium`, installed by
// scripts/setup.sh) loads pages served from a generated run. After the scripts ran, the DOM must hold the
// drawn page (the script marks <main data-rendered="...">), the episode page its map and step slider, the
// page's error box (window.onerror, unhandled rejections) nothing, Chromium's console log no error, and a
// screenshot must not be blank. A missing browser fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "core/image.h"
#include "task/path_colours.h"
#include "test_support.h"
#include "viewer_fixture.h"

namespace fs = std::filesystem;
using namespace rvinav;

namespace {

struct BrowserRun {
  int status = -1;
  std::string dom;      // with --dump-dom
  std::string console;  // Chromium's log (stderr), where page console messages appear as CONSOLE lines
};

// `mode` is "--dump-dom" or "--screenshot=<png>".
BrowserRun chromium(const std::string& url, const std::string& mode, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  // --no-sandbox: CI runs as root, where Chromium's sandbox refuses to start. --virtual-time-budget lets
  // the page's fetches and scripts finish before the DOM is dumped or the picture taken.
  const std::string cmd = "timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
                          "--no-first-run --user-data-dir=" + (dir / "profile").string() +
                          " --enable-logging=stderr --v=0 --virtual-time-budget=15000 --window-size=1400,1000 " + mode +
                          " '" + url + "' > " + out.string() + " 2> " + err.string();
  BrowserRun r;
  r.status = std::system(cmd.c_str());
  r.dom = test::read_text(out);
  r.console = test::read_text(err);
  return r;
}

// Console lines the page produced (Chromium logs them as `CONSOLE(...)` / "Uncaught ...").
std::vector<std::string> console_errors(const std::string& log) {
  std::vector<std::string> out;
  size_t at = 0;
  while (at < log.size()) {
    size_t end = log.find('\n', at);
    if (end == std::string::npos) end = log.size();
    const std::string line = log.substr(at, end - at);
    if (line.find("CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos) out.push_back(line);
    at = end + 1;
  }
  return out;
}

}  // namespace

namespace {

// The value of `attribute` on the element with id `id` in a DOM dump ("" when either is missing).
std::string attribute_of(const std::string& dom, const std::string& id, const std::string& attribute) {
  const size_t at = dom.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  const size_t open = dom.rfind('<', at), close = dom.find('>', at);
  const std::string element = dom.substr(open, close - open);
  const size_t a = element.find(" " + attribute + "=\"");
  if (a == std::string::npos) return "";
  const size_t from = a + attribute.size() + 3;
  return element.substr(from, element.find('"', from) - from);
}

}  // namespace

TEST(ViewerBrowser, EpisodePageDrawsMapAndSliderWithoutScriptErrors) {
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0) << "chromium is not installed (scripts/setup.sh installs it)";
  test::ServedViewer v(test::viewer_run());
  const fs::path dir = test::scratch_dir("viewer_browser");
  const std::string base = "http://127.0.0.1:" + std::to_string(v.port()) + "/";
  const std::string id = test::viewer_episode_id();
  const std::string episode = base + "#/episode?dir=results/oracle-graph&split=train&tag=0&id=" + id;

  BrowserRun r = chromium(episode, "--dump-dom", dir);
  ASSERT_EQ(r.status, 0) << r.console.substr(0, 2000);
  EXPECT_NE(r.dom.find("data-rendered=\"episode\""), std::string::npos) << r.dom.substr(0, 3000);
  EXPECT_NE(r.dom.find("id=\"map\""), std::string::npos);
  EXPECT_NE(r.dom.find("id=\"step-slider\""), std::string::npos);
  // The map holds the rooms, the reference path and the agent's path with points (drawn by the script).
  EXPECT_NE(r.dom.find("<polygon points=\""), std::string::npos);
  // (std::regex recurses per character and overflows the stack on a DOM this long: plain finds.)
  const size_t tag = r.dom.rfind("<polyline", r.dom.find("id=\"agent-path\""));
  ASSERT_NE(tag, std::string::npos);
  const std::string element = r.dom.substr(tag, r.dom.find('>', tag) - tag);
  const size_t pts = element.find("points=\"");
  ASSERT_NE(pts, std::string::npos) << element;
  EXPECT_GT(std::count(element.begin() + pts, element.end(), ','), 1) << element;  // more than one point
  // Drawn in the colours of the videos and `rvinav show` (task/path_colours.h), which the episode JSON carries.
  EXPECT_EQ(attribute_of(r.dom, "agent-path", "stroke"), hex(path_colour::agent));
  EXPECT_EQ(attribute_of(r.dom, "reference", "stroke"), hex(path_colour::reference));
  EXPECT_EQ(attribute_of(r.dom, "goal", "fill"), hex(path_colour::goal));
  EXPECT_NE(r.dom.find("class=\"candidate\""), std::string::npos);  // the waypoint decision at the last step
  EXPECT_NE(r.dom.find("action STOP"), std::string::npos);            // the per-step record of the last action
  // The panorama and depth at the step, rendered by the server (a failed image load would be a console error).
  EXPECT_NE(r.dom.find("id=\"panorama\""), std::string::npos);
  EXPECT_NE(r.dom.find("src=\"api/view?"), std::string::npos);
  EXPECT_EQ(r.dom.find("class=\"js-error\""), std::string::npos) << r.dom.substr(r.dom.find("js-errors"), 600);
  EXPECT_TRUE(console_errors(r.console).empty()) << console_errors(r.console).front();

  // The other pages render too: index, the sortable episode list, the training curves.
  for (const auto& [hash, page] : std::vector<std::pair<std::string, std::string>>{
           {"#/", "index"},
           {"#/evaluation?dir=results/oracle-graph&split=train&tag=0", "evaluation"},
           {"#/curves?dir=checkpoints/tiny", "curves"}}) {
    BrowserRun p = chromium(base + hash, "--dump-dom", dir);
    EXPECT_NE(p.dom.find("data-rendered=\"" + page + "\""), std::string::npos) << page << ": " << p.dom.substr(0, 2000);
    EXPECT_EQ(p.dom.find("class=\"js-error\""), std::string::npos) << page;
    EXPECT_TRUE(console_errors(p.console).empty()) << page << ": " << console_errors(p.console).front();
  }
  // Another run's path on the same episode (here the same run again, which is enough to draw it).
  BrowserRun two = chromium(episode + "&other=results/oracle-graph", "--dump-dom", dir);
  EXPECT_NE(two.dom.find("class=\"other-path\""), std::string::npos) << two.dom.substr(0, 2000);
  EXPECT_EQ(two.dom.find("class=\"js-error\""), std::string::npos);
  // An error in a request is shown on the page, not thrown away.
  BrowserRun bad = chromium(base + "#/episode?dir=results/oracle-graph&split=train&tag=0&id=nope", "--dump-dom", dir);
  EXPECT_NE(bad.dom.find("data-rendered=\"error\""), std::string::npos);
  EXPECT_NE(bad.dom.find("HTTP 404"), std::string::npos);

  // The screenshot: many distinct colours, and no colour covering nearly all of it.
  const fs::path png = dir / "episode.png";
  BrowserRun shot = chromium(episode, "--screenshot=" + png.string(), dir);
  ASSERT_EQ(shot.status, 0) << shot.console.substr(0, 2000);
  const ImageU8 img = read_png(png.string());
  ASSERT_EQ(img.width, 1400);
  ASSERT_EQ(img.height, 1000);
  std::map<uint32_t, size_t> colours;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      uint32_t c = 0;
      for (int k = 0; k < std::min(3, img.channels); ++k) c = c << 8 | img.at(x, y, k);
      ++colours[c];
    }
  size_t most = 0;
  for (const auto& [c, n] : colours) most = std::max(most, n);
  EXPECT_GT(colours.size(), 50u);
  EXPECT_LT(static_cast<double>(most) / (img.width * img.height), 0.9);
  // The map's floor colour (#f4f1e8) covers a real part of the picture.
  EXPECT_GT(colours[0xf4f1e8], 10000u);
}


// Issue 25: an ISR checkpoint's step records carry the true and predicted ego maps, and the episode page
// draws both side by side at the slider's step (canvases whose pixels hold the cells' colours) with a
// legend; the oracle's page, whose records have none, leaves them out.
TEST(ViewerBrowser, EpisodePageDrawsTheTrueAndPredictedEgoMaps) {
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0) << "chromium is not installed (scripts/setup.sh installs it)";
  test::ServedViewer v(test::viewer_run());
  const fs::path dir = test::scratch_dir("viewer_browser_ego_maps");
  const std::string base = "http://127.0.0.1:" + std::to_string(v.port()) + "/";
  const std::string id = test::viewer_episode_id("isr-tiny");
  BrowserRun r = chromium(base + "#/episode?dir=results/isr-tiny&split=train&tag=0&id=" + id, "--dump-dom", dir);
  ASSERT_EQ(r.status, 0) << r.console.substr(0, 2000);
  ASSERT_NE(r.dom.find("data-rendered=\"episode\""), std::string::npos) << r.dom.substr(0, 3000);
  EXPECT_EQ(r.dom.find("class=\"js-error\""), std::string::npos) << r.dom.substr(r.dom.find("js-errors"), 600);
  EXPECT_TRUE(console_errors(r.console).empty()) << console_errors(r.console).front();
  // The true map has observed and never-observed cells at the last step: two colours at least; the
  // predicted map a class in every cell: one at least (a canvas nothing was drawn on has none).
  const std::string truth = attribute_of(r.dom, "ego-map-true", "data-colours");
  const std::string predicted = attribute_of(r.dom, "ego-map-predicted", "data-colours");
  ASSERT_FALSE(truth.empty()) << "no drawn true map";
  ASSERT_FALSE(predicted.empty()) << "no drawn predicted map";
  EXPECT_GE(std::stoi(truth), 2);
  EXPECT_GE(std::stoi(predicted), 1);
  EXPECT_NE(r.dom.find("id=\"ego-map-legend\""), std::string::npos);
  EXPECT_NE(r.dom.find("not observed"), std::string::npos);  // the legend names the true map's unseen cells

  BrowserRun oracle = chromium(base + "#/episode?dir=results/oracle-graph&split=train&tag=0&id=" + test::viewer_episode_id(),
                               "--dump-dom", dir);
  ASSERT_NE(oracle.dom.find("data-rendered=\"episode\""), std::string::npos);
  EXPECT_EQ(oracle.dom.find("id=\"ego-maps\""), std::string::npos);
}
