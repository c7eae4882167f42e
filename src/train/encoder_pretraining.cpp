#include "train/encoder_pretraining.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/threads.h"
#include "model/image_encoders.h"
#include "model/torch_threads.h"
#include "render/vsp_labels.h"
#include "scene/house_set.h"
#include "scene/mpcat40.h"
#include "scene/scene_io.h"
#include "sim/scene_model.h"
#include "task/episode.h"
#include "train/frozen_encoders.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

torch::Tensor rgb_batch(const ViewSet& v, const torch::Tensor& idx) {
  auto all = torch::from_blob(const_cast<uint8_t*>(v.rgb.data()), {v.n, v.height, v.width, 3}, torch::kUInt8);
  return all.index_select(0, idx).permute({0, 3, 1, 2}).to(torch::kFloat32).div_(255.0).contiguous();
}

torch::Tensor depth_batch(const ViewSet& v, const torch::Tensor& idx) {
  auto all = torch::from_blob(const_cast<float*>(v.depth.data()), {v.n, 1, v.height, v.width}, torch::kFloat32);
  return all.index_select(0, idx);
}

torch::Tensor float_rows(const std::vector<float>& data, int64_t n, int64_t cols, const torch::Tensor& idx) {
  return torch::from_blob(const_cast<float*>(data.data()), {n, cols}, torch::kFloat32).index_select(0, idx);
}

torch::Tensor long_rows(const std::vector<int64_t>& data, int64_t n, int64_t cols, const torch::Tensor& idx) {
  return torch::from_blob(const_cast<int64_t*>(data.data()), {n, cols}, torch::kInt64).index_select(0, idx);
}

torch::Tensor long_rows(const std::vector<int64_t>& data, const torch::Tensor& idx) {
  return long_rows(data, static_cast<int64_t>(data.size()), 1, idx).squeeze(1);
}

// Frozen features of the views `idx` (all when undefined), [n, dim].
torch::Tensor features(model::CnnImageEncoder& enc, const ViewSet& v, bool rgb, torch::Tensor idx = {}) {
  if (!idx.defined()) idx = torch::arange(v.n, torch::kInt64);
  std::vector<torch::Tensor> out;
  const int64_t chunk = 256;
  for (int64_t s = 0; s < idx.size(0); s += chunk) {
    auto part = idx.slice(0, s, std::min(idx.size(0), s + chunk));
    out.push_back(enc.encode(rgb ? rgb_batch(v, part) : depth_batch(v, part)));
  }
  return torch::cat(out, 0);
}

double majority_rate(const std::vector<int64_t>& labels, int64_t classes) {
  if (labels.empty()) return 0;
  std::vector<int64_t> count(static_cast<size_t>(classes), 0);
  for (int64_t l : labels) ++count[static_cast<size_t>(l)];
  return static_cast<double>(*std::max_element(count.begin(), count.end())) / static_cast<double>(labels.size());
}

// One linear head per target on an encoder's feature. `first` and `second` are encoders v0's two heads
// (created first, so the small preset draws the same initial weights as before); `third` and `fourth`
// exist with the full targets.
struct Heads : torch::nn::Module {
  Heads(int64_t in, int64_t a, int64_t b, int64_t c = 0, int64_t d = 0) {
    first = register_module("first", torch::nn::Linear(in, a));
    second = register_module("second", torch::nn::Linear(in, b));
    if (c > 0) third = register_module("third", torch::nn::Linear(in, c));
    if (d > 0) fourth = register_module("fourth", torch::nn::Linear(in, d));
  }
  torch::nn::Linear first{nullptr}, second{nullptr}, third{nullptr}, fourth{nullptr};
};

std::vector<torch::Tensor> all_parameters(model::CnnImageEncoder& enc, Heads& heads) {
  auto p = enc.module()->parameters();
  for (auto& h : heads.parameters()) p.push_back(h);
  return p;
}

std::unique_ptr<model::CnnImageEncoder> make_encoder(int64_t in, int64_t out, int64_t width, const std::string& arch,
                                                     uint64_t seed) {
  torch::manual_seed(seed);
  return std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{in, out, width, arch});
}

std::string report_path_for(const std::string& out_path) {
  fs::path p(out_path);
  return (p.parent_path() / (p.stem().string() + ".report.json")).string();
}

// Batch-time augmentation that transfers across materials and lighting: a brightness and a per-channel
// colour gain for RGB, and one vertical shift (edge rows repeated) applied to the RGB and the depth image of
// a view alike. A small pitch change moves the image rows by about f·tan(pitch) (3 px ≈ 5° at 64 px, 90°
// HFOV); the renderer has no pitch, so the shift stands in for it.
void augment_batch(torch::Tensor& rgb, torch::Tensor& depth, int max_shift, Rng& rng) {
  const int64_t B = rgb.size(0), H = rgb.size(2);
  std::vector<float> gains(static_cast<size_t>(B) * 3);
  for (int64_t b = 0; b < B; ++b) {
    const double brightness = rng.uniform(0.75, 1.25);
    for (int c = 0; c < 3; ++c) gains[static_cast<size_t>(b * 3 + c)] = static_cast<float>(brightness * rng.uniform(0.85, 1.15));
  }
  rgb = (rgb * torch::from_blob(gains.data(), {B, 3, 1, 1}, torch::kFloat32)).clamp_(0.0, 1.0);
  if (max_shift <= 0) return;
  std::vector<int64_t> rows(static_cast<size_t>(B * H));
  for (int64_t b = 0; b < B; ++b) {
    const int64_t shift = rng.uniform_int(-max_shift, max_shift);
    for (int64_t r = 0; r < H; ++r) rows[static_cast<size_t>(b * H + r)] = b * H + std::clamp<int64_t>(r - shift, 0, H - 1);
  }
  auto idx = torch::from_blob(rows.data(), {B * H}, torch::kInt64);
  auto shift_rows = [&](const torch::Tensor& x) {  // [B, C, H, W] → rows gathered per view
    auto t = x.transpose(1, 2).reshape({B * H, x.size(1), x.size(3)}).index_select(0, idx);
    return t.reshape({B, H, x.size(1), x.size(3)}).transpose(1, 2).contiguous();
  };
  rgb = shift_rows(rgb);
  depth = shift_rows(depth);
}

void set_lr(torch::optim::Optimizer& opt, double lr) {
  for (auto& g : opt.param_groups()) static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
}

}  // namespace

HouseGeneratorConfig default_encoder_houses() {
  HouseGeneratorConfig h;
  h.seed = 1000;
  return h;
}

void apply_encoder_preset(EncoderPretrainConfig& c, const std::string& preset) {
  EncoderPretrainConfig d;
  d.scenes_dir = c.scenes_dir;
  d.probe_scenes_dir = c.probe_scenes_dir;
  d.probe_scene_ids = c.probe_scene_ids;
  d.sim = c.sim;
  if (preset == "small") {
    c = d;  // encoders v0, the defaults
  } else if (preset == "full") {
    d.num_scenes = 150;
    d.views_per_scene = 700;  // 105,000 views
    d.epochs = 3;
    d.arch = "resnet";
    d.width = 24;             // RGB 24-48-96-192 channels
    d.depth_width = 16;       // depth 16-32-64-128
    d.depth_bins = 16;
    d.full_targets = true;
    d.augment = true;
    d.height_jitter = 0.1;
    d.max_shift_px = 3;
    d.cosine_lr = true;
    d.probe_views_per_scene = 500;
    d.probe_fit_views = 20000;
    d.place_pairs_per_scene = 40;
    c = d;
  } else if (preset == "v2") {
    // encoders v2 (models/encoders-v2.pt): v1 trained twice as long, with the presence and blocked-ahead
    // terms scaled up (DECISIONS.md "Encoders v2").
    apply_encoder_preset(c, "full");
    c.epochs = 6;
    c.presence_weight = 5;
    c.blocked_weight = 3;
  } else {
    fail("encoders", "", "preset", "unknown preset '" + preset + "' (small, full or v2)");
  }
}

void EncoderPretrainConfig::validate(const std::string& source) const {
  if (scenes_dir.empty()) fail(source, "", "scenes_dir", "must not be empty");
  check_range(source, "num_scenes", num_scenes, 1, 100000);
  check_range(source, "views_per_scene", views_per_scene, 1, 1000000);
  check_range(source, "epochs", epochs, 0, 10000);
  check_range(source, "batch", batch, 1, 100000);
  check_range(source, "lr", lr, 1e-8, 10);
  check_range(source, "weight_decay", weight_decay, 0, 10);
  check_range(source, "rgb_dim", static_cast<double>(rgb_dim), 1, 65536);
  check_range(source, "depth_dim", static_cast<double>(depth_dim), 1, 65536);
  if (arch != "conv4" && arch != "resnet") fail(source, "", "arch", "must be conv4 or resnet, got '" + arch + "'");
  check_range(source, "width", static_cast<double>(width), 1, 1024);
  check_range(source, "depth_width", static_cast<double>(depth_width), 0, 1024);
  check_range(source, "depth_bins", depth_bins, 1, 256);
  check_range(source, "blocked_distance", blocked_distance, 0.05, 10);
  check_range(source, "height_jitter", height_jitter, 0, 0.5);
  check_range(source, "max_shift_px", max_shift_px, 0, 64);
  check_range(source, "presence_weight", presence_weight, 0, 1000);
  check_range(source, "blocked_weight", blocked_weight, 0, 1000);
  check_range(source, "probe_views_per_scene", probe_views_per_scene, 1, 1000000);
  check_range(source, "probe_iters", probe_iters, 1, 1000000);
  check_range(source, "probe_fit_views", static_cast<double>(probe_fit_views), 0, 1e9);
  check_range(source, "place_pairs_per_scene", place_pairs_per_scene, 0, 100000);
  check_range(source, "place_radius", place_radius, 0.01, 10);
  house.validate(source + ".house");
  sim.validate(source + ".sim");
  if (sim.camera.width < 16 || sim.camera.height < 16)
    fail(source, "sim.camera", "width", "the CNN encoders need views of at least 16x16 pixels");
  if (depth_bins > sim.camera.width) fail(source, "", "depth_bins", "more bins than image columns");
  if (max_shift_px >= sim.camera.height) fail(source, "", "max_shift_px", "must be below the view height");
}

void to_json(Json& j, const EncoderPretrainConfig& c) {
  j = Json{{"scenes_dir", c.scenes_dir},
           {"num_scenes", c.num_scenes},
           {"house", c.house},
           {"first_house", c.first_house},
           {"views_per_scene", c.views_per_scene},
           {"epochs", c.epochs},
           {"batch", c.batch},
           {"lr", c.lr},
           {"weight_decay", c.weight_decay},
           {"seed", c.seed},
           {"rgb_dim", c.rgb_dim},
           {"depth_dim", c.depth_dim},
           {"arch", c.arch},
           {"width", c.width},
           {"depth_width", c.depth_width},
           {"depth_bins", c.depth_bins},
           {"blocked_distance", c.blocked_distance},
           {"full_targets", c.full_targets},
           {"augment", c.augment},
           {"height_jitter", c.height_jitter},
           {"max_shift_px", c.max_shift_px},
           {"cosine_lr", c.cosine_lr},
           {"presence_weight", c.presence_weight},
           {"blocked_weight", c.blocked_weight},
           {"probe_scenes_dir", c.probe_scenes_dir},
           {"probe_scene_ids", c.probe_scene_ids},
           {"probe_views_per_scene", c.probe_views_per_scene},
           {"probe_iters", c.probe_iters},
           {"probe_fit_views", c.probe_fit_views},
           {"place_pairs_per_scene", c.place_pairs_per_scene},
           {"place_radius", c.place_radius},
           {"sim", c.sim}};
}

void from_json(const Json& j, EncoderPretrainConfig& c) {
  const EncoderPretrainConfig d;
  c.scenes_dir = j.value("scenes_dir", d.scenes_dir);
  c.num_scenes = j.value("num_scenes", d.num_scenes);
  c.house = j.contains("house") ? j.at("house").get<HouseGeneratorConfig>() : d.house;
  c.first_house = j.value("first_house", d.first_house);
  c.views_per_scene = j.value("views_per_scene", d.views_per_scene);
  c.epochs = j.value("epochs", d.epochs);
  c.batch = j.value("batch", d.batch);
  c.lr = j.value("lr", d.lr);
  c.weight_decay = j.value("weight_decay", d.weight_decay);
  c.seed = j.value("seed", d.seed);
  c.rgb_dim = j.value("rgb_dim", d.rgb_dim);
  c.depth_dim = j.value("depth_dim", d.depth_dim);
  c.arch = j.value("arch", d.arch);
  c.width = j.value("width", d.width);
  c.depth_width = j.value("depth_width", d.depth_width);
  c.depth_bins = j.value("depth_bins", d.depth_bins);
  c.blocked_distance = j.value("blocked_distance", d.blocked_distance);
  c.full_targets = j.value("full_targets", d.full_targets);
  c.augment = j.value("augment", d.augment);
  c.height_jitter = j.value("height_jitter", d.height_jitter);
  c.max_shift_px = j.value("max_shift_px", d.max_shift_px);
  c.cosine_lr = j.value("cosine_lr", d.cosine_lr);
  c.presence_weight = j.value("presence_weight", d.presence_weight);
  c.blocked_weight = j.value("blocked_weight", d.blocked_weight);
  c.probe_scenes_dir = j.value("probe_scenes_dir", d.probe_scenes_dir);
  c.probe_scene_ids = j.value("probe_scene_ids", d.probe_scene_ids);
  c.probe_views_per_scene = j.value("probe_views_per_scene", d.probe_views_per_scene);
  c.probe_iters = j.value("probe_iters", d.probe_iters);
  c.probe_fit_views = j.value("probe_fit_views", d.probe_fit_views);
  c.place_pairs_per_scene = j.value("place_pairs_per_scene", d.place_pairs_per_scene);
  c.place_radius = j.value("place_radius", d.place_radius);
  c.sim = j.contains("sim") ? j.at("sim").get<SimConfig>() : d.sim;
}

void to_json(Json& j, const EncoderPretrainReport& r) {
  j = Json{{"config", r.config},
           {"encoder_scene_ids", r.encoder_scene_ids},
           {"train_views", r.train_views},
           {"probe_views", r.probe_views},
           {"fit_views", r.fit_views},
           {"rgb_loss", r.rgb_loss},
           {"depth_loss", r.depth_loss},
           {"blocked_rate", r.blocked_rate},
           {"probes", r.probes},
           {"weights_fingerprint", r.weights_fingerprint},
           {"seconds_render", r.seconds_render},
           {"seconds_train", r.seconds_train},
           {"seconds_probe", r.seconds_probe},
           {"encoders_path", r.encoders_path},
           {"report_path", r.report_path}};
}

std::vector<std::string> episode_split_scene_ids(const std::string& episodes_path) {
  const VlnEpisodeSet set = load_vln_episodes(episodes_path);
  std::set<std::string> ids;
  for (const auto& e : set.episodes) ids.insert(e.scene_id);
  if (ids.empty()) fail(episodes_path, "", "episodes", "no episodes, so no probe scenes");
  return {ids.begin(), ids.end()};
}

namespace {

// The probes of a trained pair (and of the same networks at their initial weights) on `fit` (encoder
// houses) and `probe` (the probe houses) views, plus place retrieval on `places` when it has panoramas.
std::vector<ProbeResult> run_probes(const EncoderPretrainConfig& cfg, const ViewSet& train, const ViewSet& probe,
                                    const PlaceSet& places, model::CnnImageEncoder& rgb, model::CnnImageEncoder& depth,
                                    model::CnnImageEncoder& rgb0, model::CnnImageEncoder& depth0, int64_t* fit_views) {
  // The fitting views, evenly spread over the houses (the probes are linear: 20,000 are plenty).
  const int64_t m = cfg.probe_fit_views > 0 ? std::min(train.n, cfg.probe_fit_views) : train.n;
  std::vector<int64_t> pick(static_cast<size_t>(m));
  for (int64_t i = 0; i < m; ++i) pick[static_cast<size_t>(i)] = i * train.n / m;
  auto fit = torch::tensor(pick, torch::kInt64);
  *fit_views = m;
  std::vector<int64_t> fit_room, fit_view_room;
  for (int64_t i : pick) {
    fit_room.push_back(train.room[static_cast<size_t>(i)]);
    if (train.full_targets) fit_view_room.push_back(train.view_room[static_cast<size_t>(i)]);
  }
  const uint64_t probe_seed = hash_combine(cfg.seed, hash_string("probe"));
  const int64_t room_classes = static_cast<int64_t>(encoder_room_types().size());
  auto frgb = features(rgb, train, true, fit), frgb0 = features(rgb0, train, true, fit);
  auto fdep = features(depth, train, false, fit), fdep0 = features(depth0, train, false, fit);
  auto prgb = features(rgb, probe, true), prgb0 = features(rgb0, probe, true);
  auto pdep = features(depth, probe, false), pdep0 = features(depth0, probe, false);
  auto hist_tr = float_rows(train.fraction, train.n, kLayoutClasses, fit);
  auto hist_te = torch::from_blob(const_cast<float*>(probe.fraction.data()), {probe.n, kLayoutClasses}, torch::kFloat32);

  std::vector<ProbeResult> out;
  auto base = [&](const std::string& task, const std::string& metric, int64_t classes) {
    ProbeResult p;
    p.task = task, p.metric = metric, p.classes = classes;
    p.train_views = m, p.eval_views = probe.n;
    return p;
  };
  auto classify = [&](const std::string& task, const torch::Tensor& xtr, const torch::Tensor& xtr0,
                      const torch::Tensor& xte, const torch::Tensor& xte0, const std::vector<int64_t>& ytr,
                      const std::vector<int64_t>& yte, int64_t classes, bool ceiling) {
    ProbeResult p = base(task, "accuracy", classes);
    auto a = torch::tensor(ytr, torch::kInt64), b = torch::tensor(yte, torch::kInt64);
    p.trained = probe_accuracy(xtr, a, xte, b, classes, cfg.probe_iters, probe_seed);
    p.random_init = probe_accuracy(xtr0, a, xte0, b, classes, cfg.probe_iters, probe_seed);
    p.baseline = majority_rate(yte, classes), p.baseline_name = "majority";
    if (ceiling) p.ceiling = probe_accuracy(hist_tr, a, hist_te, b, classes, cfg.probe_iters, probe_seed);
    out.push_back(p);
  };
  classify("room_type (rgb)", frgb, frgb0, prgb, prgb0, fit_room, probe.room, room_classes, true);
  if (train.full_targets)
    classify("view_room_type (rgb)", frgb, frgb0, prgb, prgb0, fit_view_room, probe.view_room, room_classes, true);
  {
    ProbeResult p = base("object_presence (rgb)", "mAP", kVspCategories);
    auto ytr = float_rows(train.presence, train.n, kVspCategories, fit);
    auto yte = torch::from_blob(const_cast<float*>(probe.presence.data()), {probe.n, kVspCategories}, torch::kFloat32);
    std::vector<double> ap, ap0;
    p.trained = probe_mean_ap(frgb, ytr, prgb, yte, cfg.probe_iters, probe_seed, &ap);
    p.random_init = probe_mean_ap(frgb0, ytr, prgb0, yte, cfg.probe_iters, probe_seed, &ap0);
    p.baseline = prevalence_mean_ap(yte), p.baseline_name = "prevalence";
    const auto cols = scorable_columns(yte);
    const auto rate = yte.to(torch::kFloat64).mean(0);
    for (size_t k = 0; k < cols.size(); ++k)  // column c is mpcat40 category c + 1 (vsp_labels.h)
      p.per_class.push_back({std::string(mpcat40_name(static_cast<int>(cols[k]) + 1)), rate[cols[k]].item<double>(),
                             ap[k], ap0[k]});
    out.push_back(p);
  }
  std::vector<int64_t> fit_blocked;
  for (int64_t i : pick) fit_blocked.push_back(train.blocked[static_cast<size_t>(i)]);
  classify("blocked_ahead (depth)", fdep, fdep0, pdep, pdep0, fit_blocked, probe.blocked, 2, false);
  {
    ProbeResult p = base("free_space (depth)", "R2", train.bins);
    auto ytr = float_rows(train.free_space, train.n, train.bins, fit);
    auto yte = torch::from_blob(const_cast<float*>(probe.free_space.data()), {probe.n, probe.bins}, torch::kFloat32);
    p.trained = probe_r2(fdep, ytr, pdep, yte);
    p.random_init = probe_r2(fdep0, ytr, pdep0, yte);
    p.baseline = probe_r2(fdep, ytr, pdep, yte, true), p.baseline_name = "train mean";
    out.push_back(p);
  }
  if (places.views.n > 0) {
    // A panorama's descriptor: its views' standardised RGB and depth features, averaged over the views
    // (so a turn in place changes little), then compared by cosine.
    const int64_t P = places.views.n / places.K;
    auto describe = [&](model::CnnImageEncoder& r, model::CnnImageEncoder& d, const torch::Tensor& ref_r,
                        const torch::Tensor& ref_d) {
      auto zr = (features(r, places.views, true) - ref_r.mean(0, true)) / (ref_r.std(0, true, true) + 1e-6);
      auto zd = (features(d, places.views, false) - ref_d.mean(0, true)) / (ref_d.std(0, true, true) + 1e-6);
      return torch::cat({zr, zd}, 1).reshape({P, places.K, -1}).mean(1);
    };
    auto pos = torch::from_blob(const_cast<double*>(places.positions.data()), {P, 2}, torch::kFloat64);
    ProbeResult p = base("place_retrieval (rgb+depth)", "AUC", 2);
    p.train_views = 0, p.eval_views = places.views.n;
    p.trained = place_retrieval_auc(describe(rgb, depth, frgb, fdep), pos, places.house, cfg.place_radius);
    p.random_init = place_retrieval_auc(describe(rgb0, depth0, frgb0, fdep0), pos, places.house, cfg.place_radius);
    p.baseline = 0.5, p.baseline_name = "chance";
    auto hist = torch::from_blob(const_cast<float*>(places.views.fraction.data()), {places.views.n, kLayoutClasses},
                                 torch::kFloat32);
    p.ceiling = place_retrieval_auc(hist.reshape({P, places.K, kLayoutClasses}).mean(1), pos, places.house,
                                    cfg.place_radius);
    out.push_back(p);
  }
  return out;
}

}  // namespace

EncoderPretrainReport run_encoder_pretraining(const EncoderPretrainConfig& cfg, const std::string& out_path) {
  cfg.validate("encoders");
  model::apply_torch_threads();
  EncoderPretrainReport rep;
  rep.config = cfg;
  rep.encoders_path = out_path;
  rep.report_path = report_path_for(out_path);

  // (a) The encoder houses: their own folder, indices and seed, so no episode split shares a scene.
  const HouseGenerator gen(cfg.house);
  std::vector<std::string> glbs;
  bool missing = false;
  for (int i = 0; i < cfg.num_scenes; ++i) {
    const std::string id = HouseGenerator::scene_id(cfg.first_house + static_cast<uint64_t>(i));
    rep.encoder_scene_ids.push_back(id);
    glbs.push_back(scene_glb_path(cfg.scenes_dir, id));
    missing = missing || !fs::exists(glbs.back()) || !fs::exists(scene_sidecar_path(glbs.back()));
  }
  if (missing) {
    spdlog::info("generating {} encoder houses into {}", cfg.num_scenes, cfg.scenes_dir);
    generate_house_set(gen, cfg.scenes_dir, cfg.first_house, cfg.num_scenes);
  }
  // Houses left by another generator config would silently train on something else.
  const Json want_house = cfg.house;
  auto check_house = [&](const SceneModel& m) {
    const Json& gp = m.scene().generator_params;
    if (!gp.is_object() || gp.value("config", Json()) != want_house)
      fail(m.source(), "generator_params", "config",
           "this encoder house was generated with other settings; remove " + cfg.scenes_dir +
               " or choose another scenes_dir");
  };

  // (b, c) Labelled views.
  auto t0 = Clock::now();
  EncoderViewOptions vo;
  vo.camera = cfg.sim.camera;
  vo.depth_bins = cfg.depth_bins;
  vo.blocked_distance = cfg.blocked_distance;
  vo.full_targets = cfg.full_targets;
  vo.height_jitter = cfg.height_jitter;
  const ViewSet train = render_views(glbs, cfg.sim, vo, cfg.views_per_scene, cfg.seed, "encoder views", check_house);
  ViewSet probe;
  PlaceSet places;
  if (!cfg.probe_scene_ids.empty()) {
    std::vector<std::string> probe_glbs;
    for (const auto& id : cfg.probe_scene_ids) probe_glbs.push_back((fs::path(cfg.probe_scenes_dir) / id).string());
    EncoderViewOptions po = vo;
    po.height_jitter = 0;  // the probe sees what the policy sees
    probe = render_views(probe_glbs, cfg.sim, po, cfg.probe_views_per_scene, cfg.seed, "probe views");
    if (cfg.place_pairs_per_scene > 0)
      places = render_place_pairs(probe_glbs, cfg.sim, cfg.sim.camera, cfg.sim.num_views, cfg.place_pairs_per_scene,
                                  cfg.place_radius, cfg.seed);
  }
  rep.seconds_render = seconds_since(t0);
  rep.train_views = train.n;
  rep.probe_views = probe.n;
  rep.blocked_rate =
      static_cast<double>(std::count(train.blocked.begin(), train.blocked.end(), 1)) / static_cast<double>(train.n);

  // (d) Training. Both networks start from seeded weights; the untrained copies are the probe's baseline.
  t0 = Clock::now();
  const int64_t room_classes = static_cast<int64_t>(encoder_room_types().size());
  const int64_t depth_width = cfg.depth_width > 0 ? cfg.depth_width : cfg.width;
  const uint64_t rgb_seed = hash_combine(cfg.seed, hash_string("rgb encoder"));
  const uint64_t depth_seed = hash_combine(cfg.seed, hash_string("depth encoder"));
  const bool full = cfg.full_targets;
  constexpr int64_t kLayoutCells = kLayoutGrid * kLayoutGrid, kOccCells = kOccupancyGrid * kOccupancyGrid;
  auto rgb = make_encoder(3, cfg.rgb_dim, cfg.width, cfg.arch, rgb_seed);
  Heads rgb_heads(cfg.rgb_dim, kVspCategories, room_classes, full ? room_classes : 0,
                  full ? kLayoutCells * kLayoutClasses : 0);
  auto depth = make_encoder(1, cfg.depth_dim, depth_width, cfg.arch, depth_seed);
  Heads depth_heads(cfg.depth_dim, cfg.depth_bins, 1, full ? kOccCells : 0);
  torch::optim::AdamW rgb_opt(all_parameters(*rgb, rgb_heads),
                              torch::optim::AdamWOptions(cfg.lr).weight_decay(cfg.weight_decay));
  torch::optim::AdamW depth_opt(all_parameters(*depth, depth_heads),
                                torch::optim::AdamWOptions(cfg.lr).weight_decay(cfg.weight_decay));
  const int64_t batches = (train.n + cfg.batch - 1) / cfg.batch;
  {
    namespace F = torch::nn::functional;
    Progress bar("train encoders", batches * cfg.epochs, "batches");
    rgb->module()->train();
    depth->module()->train();
    const double total_steps = static_cast<double>(batches * cfg.epochs);
    for (int epoch = 0; epoch < cfg.epochs; ++epoch) {
      std::vector<int64_t> order(static_cast<size_t>(train.n));
      for (int64_t i = 0; i < train.n; ++i) order[static_cast<size_t>(i)] = i;
      Rng rng = Rng::derive(cfg.seed, "encoder batches", static_cast<uint64_t>(epoch));
      rng.shuffle(order);
      Rng aug = Rng::derive(cfg.seed, "encoder augmentation", static_cast<uint64_t>(epoch));
      double rgb_sum = 0, depth_sum = 0;
      for (int64_t b = 0; b < batches; ++b) {
        if (cfg.cosine_lr) {
          const double lr = 0.5 * cfg.lr * (1.0 + std::cos(kPi * static_cast<double>(epoch * batches + b) / total_steps));
          set_lr(rgb_opt, lr);
          set_lr(depth_opt, lr);
        }
        const int64_t lo = b * cfg.batch, hi = std::min(train.n, lo + cfg.batch);
        auto idx = torch::from_blob(order.data() + lo, {hi - lo}, torch::kInt64).clone();
        auto rgb_in = rgb_batch(train, idx);
        auto depth_in = depth_batch(train, idx);
        if (cfg.augment) augment_batch(rgb_in, depth_in, cfg.max_shift_px, aug);

        rgb_opt.zero_grad();
        auto fr = rgb->module()->forward(rgb_in);
        auto rgb_loss =
            cfg.presence_weight *
                F::binary_cross_entropy_with_logits(rgb_heads.first->forward(fr),
                                                    float_rows(train.presence, train.n, kVspCategories, idx)) +
            F::cross_entropy(rgb_heads.second->forward(fr), long_rows(train.room, idx));
        if (full) {
          rgb_loss = rgb_loss + F::cross_entropy(rgb_heads.third->forward(fr), long_rows(train.view_room, idx)) +
                     F::cross_entropy(rgb_heads.fourth->forward(fr).reshape({-1, kLayoutClasses}),
                                      long_rows(train.layout, train.n, kLayoutCells, idx).reshape({-1}));
        }
        rgb_loss.backward();
        rgb_opt.step();

        depth_opt.zero_grad();
        auto fd = depth->module()->forward(depth_in);
        // Free space as a soft BCE target keeps both depth terms on the scale of a classification loss.
        auto depth_loss =
            F::binary_cross_entropy_with_logits(depth_heads.first->forward(fd),
                                                float_rows(train.free_space, train.n, cfg.depth_bins, idx)) +
            cfg.blocked_weight * F::binary_cross_entropy_with_logits(depth_heads.second->forward(fd).squeeze(1),
                                                                     long_rows(train.blocked, idx).to(torch::kFloat32));
        if (full) {
          // Occupancy: BCE over the observed cells only (-1 = unobserved carries no label).
          auto occ = float_rows(train.occupancy, train.n, kOccCells, idx);
          auto mask = occ.ge(0).to(torch::kFloat32);
          auto per = F::binary_cross_entropy_with_logits(depth_heads.third->forward(fd), occ.clamp_min(0),
                                                         F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
          depth_loss = depth_loss + (per * mask).sum() / mask.sum().clamp_min(1.0);
        }
        depth_loss.backward();
        depth_opt.step();

        rgb_sum += rgb_loss.item<double>();
        depth_sum += depth_loss.item<double>();
        char post[96];
        std::snprintf(post, sizeof post, "epoch %d rgb %.3f depth %.3f", epoch + 1, rgb_sum / (b + 1),
                      depth_sum / (b + 1));
        bar.set_postfix(post);
        bar.tick();
      }
      rep.rgb_loss.push_back(rgb_sum / static_cast<double>(batches));
      rep.depth_loss.push_back(depth_sum / static_cast<double>(batches));
    }
    bar.finish();
  }
  rgb->module()->eval();
  depth->module()->eval();
  rep.seconds_train = seconds_since(t0);

  // (e) Linear probes on frozen features: fit on encoder-house views, score on the probe houses.
  t0 = Clock::now();
  if (probe.n > 0) {
    auto rgb0 = make_encoder(3, cfg.rgb_dim, cfg.width, cfg.arch, rgb_seed);
    auto depth0 = make_encoder(1, cfg.depth_dim, depth_width, cfg.arch, depth_seed);
    rep.probes = run_probes(cfg, train, probe, places, *rgb, *depth, *rgb0, *depth0, &rep.fit_views);
  }
  rep.seconds_probe = seconds_since(t0);

  // (f) The frozen pair with the report inside, and the report beside it.
  FrozenEncoders frozen(std::move(rgb), std::move(depth));
  rep.weights_fingerprint = frozen.weights_fingerprint();
  const Json report = rep;
  frozen.set_info(Json{{"source", "rvinav train encoders"}, {"report", report}});
  frozen.save(out_path);
  write_json(rep.report_path, report, 2);
  return rep;
}

std::string format_probe_table(const EncoderPretrainReport& r) {
  return format_probe_table(r.probes, r.fit_views, r.probe_views, r.config.probe_scene_ids.size());
}

}  // namespace rvinav
