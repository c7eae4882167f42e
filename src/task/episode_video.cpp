#include "task/episode_video.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/path_guard.h"
#include "lang/tokenizer.h"
#include "nav/waypoint_heatmap.h"
#include "task/episode_figure.h"
#include "task/outcome_gallery.h"

namespace rvinav {

namespace {

constexpr int kStripHeight = 78;  // pixels under the views and the map: the instruction, up to 3 lines

int even_up(int x) { return x + (x & 1); }

void blit(ImageU8& dst, const ImageU8& src, int x0, int y0) {
  for (int y = 0; y < src.height && y0 + y < dst.height; ++y)
    for (int x = 0; x < src.width && x0 + x < dst.width; ++x)
      for (int k = 0; k < 3; ++k) dst.at(x0 + x, y0 + y, k) = src.at(x, y, std::min(k, src.channels - 1));
}

// Depth (metres, clipped at max_depth) as gray: near is dark, the clip distance white.
ImageU8 depth_gray(const ImageF& depth, double max_depth) {
  ImageU8 out(depth.width, depth.height, 1);
  for (size_t i = 0; i < depth.data.size(); ++i)
    out.data[i] = static_cast<uint8_t>(std::lround(255 * std::clamp(depth.data[i] / max_depth, 0.0, 1.0)));
  return out;
}

// The instruction under the views, wrapped; with word weights (one per token, [0, 1]) each token is
// shaded orange by its weight, without them the text is plain.
void draw_instruction(ImageU8& frame, int y0, const std::vector<std::string>& words, const std::vector<double>* weights,
                      const std::string& status) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, frame.width, kStripHeight);
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_move_to(cr, 8, 14);
  cairo_show_text(cr, status.c_str());
  cairo_set_font_size(cr, 13);
  double x = 8, y = 34;
  for (size_t i = 0; i < words.size(); ++i) {
    cairo_text_extents_t ext;
    const std::string w = words[i] + " ";
    cairo_text_extents(cr, w.c_str(), &ext);
    if (x + ext.x_advance > frame.width - 8 && x > 8) {
      x = 8;
      y += 18;
      if (y > kStripHeight - 4) break;
    }
    if (weights && i < weights->size()) {
      cairo_set_source_rgba(cr, 1.0, 0.55, 0.0, std::clamp((*weights)[i], 0.0, 1.0));
      cairo_rectangle(cr, x - 1, y - 13, ext.x_advance, 17);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, w.c_str());
    x += ext.x_advance;
  }
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int yy = 0; yy < kStripHeight && y0 + yy < frame.height; ++yy)
    for (int xx = 0; xx < frame.width; ++xx) {
      const uint32_t px = *reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(yy) * stride + 4 * xx);
      frame.at(xx, y0 + yy, 0) = static_cast<uint8_t>(px >> 16);
      frame.at(xx, y0 + yy, 1) = static_cast<uint8_t>(px >> 8);
      frame.at(xx, y0 + yy, 2) = static_cast<uint8_t>(px);
    }
  cairo_destroy(cr);
  cairo_surface_destroy(s);
}

}  // namespace

std::string episode_video_name(const std::string& episode_id, const EpisodeMetrics& m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "_sr%d_spl%.2f.mp4", m.success.value_or(0) > 0.5 ? 1 : 0, m.spl.value_or(0));
  return "episode_" + safe_file_name(episode_id) + buf;
}

int write_episode_video(const std::string& path, const SceneModel& scene, const SimConfig& sim, const EpisodeVideoInput& in,
                        const EpisodeVideoOptions& o) {
  const EvalEpisode& ep = *in.episode;
  const std::vector<PredictionStep>& poses = *in.path;
  if (poses.empty()) fail(path, "episode " + ep.episode_id, "path", "no recorded poses");
  if (in.steps && in.steps->size() + 1 != poses.size())
    fail(path, "episode " + ep.episode_id, "steps",
         std::to_string(in.steps->size()) + " step records for " + std::to_string(poses.size() - 1) + " actions");
  const int S = o.view_size;
  CameraSpec cam = sim.camera;
  cam.width = cam.height = S;
  RenderFlags flags;
  flags.semantic = false;

  // The map at a scale that makes it as tall as the two views (and at most three views wide).
  EpisodeFigure fig = episode_figure_of(ep, scene.scene().id, ep.task);
  fig.title = "episode " + ep.episode_id + " · " + scene.scene().id;
  const Aabb b = scene.scene().bounds();
  const Vec2 lo = habitat_to_planar(b.lo), hi = habitat_to_planar(b.hi);
  const double ex = std::max(1.0, std::abs(hi.x - lo.x)), ey = std::max(1.0, std::abs(hi.y - lo.y));
  const double ppm = std::max(4.0, std::min((2.0 * S - 80) / ey, (3.0 * S - 60) / ex));
  const EpisodeFigureFrames map(scene.scene(), fig, ppm);
  const int width = even_up(S + map.width());
  const int height = even_up(std::max(2 * S, map.height()) + kStripHeight);

  const std::vector<std::string> tokens = tokenize(ep.instruction_text);
  std::vector<std::string> words;
  for (size_t i = 0, n = ep.instruction_text.size(); i < n;) {  // the text as written, by whitespace
    while (i < n && std::isspace(static_cast<unsigned char>(ep.instruction_text[i]))) ++i;
    size_t j = i;
    while (j < n && !std::isspace(static_cast<unsigned char>(ep.instruction_text[j]))) ++j;
    if (j > i) words.push_back(ep.instruction_text.substr(i, j - i));
    i = j;
  }
  char status[160];
  std::snprintf(status, sizeof status, "SR %d  SPL %.2f  NE %.2f m", in.metrics->success.value_or(0) > 0.5 ? 1 : 0,
                in.metrics->spl.value_or(0), in.metrics->distance_to_goal.value_or(-1));

  VideoEncoder video(path, width, height, o.video);
  std::vector<Vec3> so_far;
  int decision = -1;
  Frame view;
  std::vector<double> weights;  // the last decision's W_t, shown until the next decision
  for (size_t t = 0; t < poses.size(); ++t) {
    const PredictionStep& p = poses[t];
    append_if_moved(so_far, p.position);
    if (t > 0 && in.steps) {
      const Json& d = (*in.steps)[t - 1].details;
      if (d.contains("decision") && d["decision"].is_number_integer()) decision = d["decision"].get<int>();
      if (d.contains("word_weights") && d["word_weights"].is_array()) {
        weights.clear();
        for (const Json& w : d["word_weights"]) weights.push_back(w.is_number() ? w.get<double>() : 0.0);
      }
    }
    const FigureDecision* shown = nullptr;
    FigureDecision fd;
    if (in.decisions && decision >= 0 && decision < static_cast<int>(in.decisions->size())) {
      const WaypointDecision& wd = (*in.decisions)[static_cast<size_t>(decision)];
      fd.position = wd.position;
      fd.choice = wd.choice;
      for (const Waypoint& w : wd.candidates) fd.candidates.push_back(waypoint_position(wd.position, wd.heading, w));
      shown = &fd;
    }
    scene.renderer().render(p.position, p.heading, cam, flags, view);
    ImageU8 frame(width, height, 3, 255);
    blit(frame, view.rgb, 0, 0);
    blit(frame, depth_gray(view.depth, cam.max_depth), 0, S);
    blit(frame, map.frame(so_far, p.position, p.heading, shown), S, 0);
    char line[220];
    std::snprintf(line, sizeof line, "%s  ·  step %zu of %zu%s", status, t, poses.size() - 1,
                  t > 0 && in.steps ? ((*in.steps)[t - 1].collided ? "  · slid along a wall" : "") : "");
    draw_instruction(frame, height - kStripHeight, weights.empty() ? words : tokens, weights.empty() ? nullptr : &weights,
                     line);
    video.add(frame, t + 1 == poses.size() ? 1 + o.hold_last : 1);
  }
  video.finish();
  return video.frames();
}

std::vector<size_t> chosen_video_episodes(const VideoSelection& selection, const std::vector<std::string>& evaluated) {
  std::vector<size_t> chosen;
  if (selection.ids.empty()) {
    for (size_t i = 0; i < evaluated.size() && static_cast<int>(i) < selection.count; ++i) chosen.push_back(i);
    return chosen;
  }
  for (const std::string& id : selection.ids) {
    auto it = std::find(evaluated.begin(), evaluated.end(), id);
    if (it == evaluated.end()) fail("--video-ids", "episode " + id, "", "not among the evaluated episodes");
    chosen.push_back(static_cast<size_t>(it - evaluated.begin()));
  }
  return chosen;
}

std::map<std::string, std::string> write_episode_videos(const EvalResult& result, const std::vector<EvalEpisode>& episodes,
                                                        const std::map<std::string, std::vector<WaypointDecision>>& decisions,
                                                        const SimConfig& sim, const std::string& scenes_dir,
                                                        const std::string& cache_dir,
                                                        const std::string& dir, const VideoSelection& selection,
                                                        const EpisodeVideoOptions& options) {
  std::vector<std::string> evaluated;  // result.episodes holds the first N of `episodes`, in order
  for (const EpisodeMetrics& m : result.episodes) evaluated.push_back(m.episode_id);
  const std::vector<size_t> chosen = chosen_video_episodes(selection, evaluated);
  SceneCache cache(scenes_dir, sim, cache_dir);
  std::map<std::string, std::string> written;
  for (size_t i : chosen) {
    const EvalEpisode& ep = episodes[i];
    const EpisodeMetrics& m = result.episodes[i];
    auto path = result.predictions.find(ep.episode_id);
    auto steps = result.steps.find(ep.episode_id);
    if (path == result.predictions.end() || steps == result.steps.end())
      fail("--video", "episode " + ep.episode_id, "", "the evaluation recorded no steps for it");
    auto d = decisions.find(ep.episode_id);
    EpisodeVideoInput in{&ep, &m, &path->second, &steps->second, d == decisions.end() ? nullptr : &d->second};
    const std::string name = episode_video_name(ep.episode_id, m);
    write_episode_video((std::filesystem::path(dir) / name).string(), *cache.get(ep.scene_id), sim, in, options);
    written[ep.episode_id] = name;
  }
  return written;
}

}  // namespace rvinav
