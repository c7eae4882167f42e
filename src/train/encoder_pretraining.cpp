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
#include "scene/scene_io.h"
#include "sim/scene_model.h"
#include "task/episode.h"
#include "train/frozen_encoders.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Obstacle points for the free-space target: the height band of DESIGN §4's egocentric map.
constexpr double kObstacleMin = 0.1, kObstacleMax = 1.8;  // metres above the agent's floor

// Rendered views with their labels, flattened (view-major).
struct ViewSet {
  int64_t n = 0;
  int height = 0, width = 0, bins = 0;
  std::vector<uint8_t> rgb;       // n x H x W x 3
  std::vector<float> depth;       // n x H x W, metres / max_depth in [0, 1]
  std::vector<float> presence;    // n x 40, 0/1 for mpcat40 1..40
  std::vector<int64_t> room;      // n, index into encoder_room_types()
  std::vector<float> free_space;  // n x bins, nearest obstacle z-depth / max_depth in [0, 1]
  std::vector<int64_t> blocked;   // n, 0/1

  void append(const ViewSet& o) {
    n += o.n;
    height = o.height, width = o.width, bins = o.bins;
    auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
    cat(rgb, o.rgb), cat(depth, o.depth), cat(presence, o.presence), cat(room, o.room),
        cat(free_space, o.free_space), cat(blocked, o.blocked);
  }
};

int64_t room_type_index(const std::string& type) {
  const auto& types = encoder_room_types();
  auto it = std::find(types.begin(), types.end(), type);
  return it == types.end() ? static_cast<int64_t>(types.size()) - 1 : it - types.begin();
}

// Per image-column bin: the z-depth of the nearest pixel whose 3D point lies 0.1-1.8 m above the floor
// (floor and ceiling are free space), max_depth when none; / max_depth.
void free_space_bins(const ImageF& depth, const CameraSpec& cam, int bins, float* out) {
  for (int b = 0; b < bins; ++b) out[b] = 1.0f;
  for (int row = 0; row < depth.height; ++row) {
    const double ray_y = camera_ray(cam, 0, row).y;
    for (int col = 0; col < depth.width; ++col) {
      const double d = depth.at(col, row);
      if (d >= cam.max_depth * 0.999) continue;  // nothing hit
      const double h = cam.sensor_height + d * ray_y;
      if (h < kObstacleMin || h > kObstacleMax) continue;
      const int b = std::min(bins - 1, col * bins / depth.width);
      out[b] = std::min(out[b], static_cast<float>(std::clamp(d / cam.max_depth, 0.0, 1.0)));
    }
  }
}

// `count` labelled views of one scene at navigable points with uniform headings, drawn from `rng`.
ViewSet render_scene_views(const SceneModel& model, const EncoderPretrainConfig& cfg, int count, Rng& rng) {
  const CameraSpec& cam = cfg.sim.camera;
  ViewSet vs;
  vs.height = cam.height, vs.width = cam.width, vs.bins = cfg.depth_bins;
  vs.n = count;
  const size_t px = static_cast<size_t>(cam.width) * cam.height;
  vs.rgb.resize(count * px * 3);
  vs.depth.resize(count * px);
  vs.presence.resize(static_cast<size_t>(count) * kVspCategories);
  vs.room.resize(count);
  vs.free_space.resize(static_cast<size_t>(count) * cfg.depth_bins);
  vs.blocked.resize(count);
  RenderFlags flags;
  flags.rgb = flags.depth = flags.semantic = true;
  flags.instance = false;
  Frame f;
  const Scene& scene = model.scene();
  for (int i = 0; i < count; ++i) {
    // Points in doorways can fall outside every room polygon; a few redraws keep "other" for real datasets.
    Vec3 pos = model.navmesh().random_point(rng);
    int room = scene.room_at(habitat_to_planar(pos));
    for (int tries = 0; room < 0 && tries < 20; ++tries) {
      pos = model.navmesh().random_point(rng);
      room = scene.room_at(habitat_to_planar(pos));
    }
    const double heading = rng.uniform(-M_PI, M_PI);
    model.renderer().render(pos, heading, cam, flags, f);
    std::copy(f.rgb.data.begin(), f.rgb.data.end(), vs.rgb.begin() + static_cast<std::ptrdiff_t>(i * px * 3));
    for (size_t p = 0; p < px; ++p)
      vs.depth[i * px + p] = static_cast<float>(std::clamp(f.depth.data[p] / cam.max_depth, 0.0, 1.0));
    const VspLabels v = vsp_labels(f.semantic);
    for (int c = 1; c <= kVspCategories; ++c) vs.presence[static_cast<size_t>(i) * kVspCategories + c - 1] = v.present[c];
    const Room* r = room >= 0 ? scene.room(room) : nullptr;
    vs.room[i] = r ? room_type_index(r->type) : static_cast<int64_t>(encoder_room_types().size()) - 1;
    free_space_bins(f.depth, cam, cfg.depth_bins, &vs.free_space[static_cast<size_t>(i) * cfg.depth_bins]);
    const Vec3 ahead{pos.x + cfg.blocked_distance * std::cos(heading), pos.y,
                     pos.z - cfg.blocked_distance * std::sin(heading)};
    vs.blocked[i] = model.navmesh().try_move(pos, ahead).collided ? 1 : 0;
  }
  return vs;
}

// Views of every scene (parallel over scenes, each scene's views from its own derived stream, concatenated
// in scene order: the result does not depend on the thread count).
ViewSet render_views(const std::vector<std::string>& glb_paths, const EncoderPretrainConfig& cfg, int per_scene,
                     const std::string& label, const std::function<void(const SceneModel&)>& check = {}) {
  std::vector<ViewSet> parts(glb_paths.size());
  Progress bar("render " + label, static_cast<int64_t>(glb_paths.size()) * per_scene, "views");
  parallel_for(glb_paths.size(), [&](size_t s) {
    auto model = SceneModel::load(glb_paths[s], cfg.sim);
    if (check) check(*model);
    Rng rng = Rng::derive(cfg.seed, label, s);
    parts[s] = render_scene_views(*model, cfg, per_scene, rng);
    bar.tick(per_scene);
  });
  bar.finish();
  ViewSet all;
  for (const auto& p : parts) all.append(p);
  return all;
}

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

torch::Tensor long_rows(const std::vector<int64_t>& data, const torch::Tensor& idx) {
  return torch::from_blob(const_cast<int64_t*>(data.data()), {static_cast<int64_t>(data.size())}, torch::kInt64)
      .index_select(0, idx);
}

// Frozen features of every view, [n, dim].
torch::Tensor features(model::CnnImageEncoder& enc, const ViewSet& v, bool rgb) {
  std::vector<torch::Tensor> out;
  const int64_t chunk = 256;
  for (int64_t s = 0; s < v.n; s += chunk) {
    auto idx = torch::arange(s, std::min(v.n, s + chunk), torch::kInt64);
    out.push_back(enc.encode(rgb ? rgb_batch(v, idx) : depth_batch(v, idx)));
  }
  return torch::cat(out, 0);
}

// Multinomial logistic regression on standardised features (full batch, Adam, small L2), fitted on
// (xtr, ytr); returns the accuracy on (xte, yte).
double probe_accuracy(const torch::Tensor& xtr, const torch::Tensor& ytr, const torch::Tensor& xte,
                      const torch::Tensor& yte, int64_t classes, int iters, uint64_t seed) {
  torch::manual_seed(seed);
  auto mean = xtr.mean(0, true);
  auto std = xtr.std(0, true, true) + 1e-6;
  auto a = (xtr - mean) / std, b = (xte - mean) / std;
  torch::nn::Linear lin(xtr.size(1), classes);
  torch::optim::Adam opt(lin->parameters(), torch::optim::AdamOptions(0.05));
  for (int it = 0; it < iters; ++it) {
    opt.zero_grad();
    auto loss = torch::nn::functional::cross_entropy(lin->forward(a), ytr) + 1e-3 * lin->weight.pow(2).sum();
    loss.backward();
    opt.step();
  }
  torch::NoGradGuard g;
  return lin->forward(b).argmax(1).eq(yte).to(torch::kFloat64).mean().item<double>();
}

double majority_rate(const std::vector<int64_t>& labels, int64_t classes) {
  if (labels.empty()) return 0;
  std::vector<int64_t> count(static_cast<size_t>(classes), 0);
  for (int64_t l : labels) ++count[static_cast<size_t>(l)];
  return static_cast<double>(*std::max_element(count.begin(), count.end())) / static_cast<double>(labels.size());
}

struct Heads : torch::nn::Module {
  Heads(int64_t in, int64_t a, int64_t b) {
    first = register_module("first", torch::nn::Linear(in, a));
    second = register_module("second", torch::nn::Linear(in, b));
  }
  torch::nn::Linear first{nullptr}, second{nullptr};
};

std::vector<torch::Tensor> all_parameters(model::CnnImageEncoder& enc, Heads& heads) {
  auto p = enc.module()->parameters();
  for (auto& h : heads.parameters()) p.push_back(h);
  return p;
}

std::unique_ptr<model::CnnImageEncoder> make_encoder(int64_t in, int64_t out, int64_t width, uint64_t seed) {
  torch::manual_seed(seed);
  return std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{in, out, width});
}

std::string report_path_for(const std::string& out_path) {
  fs::path p(out_path);
  return (p.parent_path() / (p.stem().string() + ".report.json")).string();
}

}  // namespace

HouseGeneratorConfig default_encoder_houses() {
  HouseGeneratorConfig h;
  h.seed = 1000;
  return h;
}

const std::vector<std::string>& encoder_room_types() {
  // The room programme of scene/floor_plan.cpp, in its order, then "other".
  static const std::vector<std::string> kTypes = {"living room", "kitchen", "hallway",      "bedroom",
                                                  "bathroom",    "dining room", "office", "closet",
                                                  "laundry room", "entryway", "family room", "other"};
  return kTypes;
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
  check_range(source, "width", static_cast<double>(width), 1, 1024);
  check_range(source, "depth_bins", depth_bins, 1, 256);
  check_range(source, "blocked_distance", blocked_distance, 0.05, 10);
  check_range(source, "probe_views_per_scene", probe_views_per_scene, 1, 1000000);
  check_range(source, "probe_iters", probe_iters, 1, 1000000);
  house.validate(source + ".house");
  sim.validate(source + ".sim");
  if (sim.camera.width < 16 || sim.camera.height < 16)
    fail(source, "sim.camera", "width", "the CNN encoders need views of at least 16x16 pixels");
  if (depth_bins > sim.camera.width) fail(source, "", "depth_bins", "more bins than image columns");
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
           {"width", c.width},
           {"depth_bins", c.depth_bins},
           {"blocked_distance", c.blocked_distance},
           {"probe_scenes_dir", c.probe_scenes_dir},
           {"probe_scene_ids", c.probe_scene_ids},
           {"probe_views_per_scene", c.probe_views_per_scene},
           {"probe_iters", c.probe_iters},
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
  c.width = j.value("width", d.width);
  c.depth_bins = j.value("depth_bins", d.depth_bins);
  c.blocked_distance = j.value("blocked_distance", d.blocked_distance);
  c.probe_scenes_dir = j.value("probe_scenes_dir", d.probe_scenes_dir);
  c.probe_scene_ids = j.value("probe_scene_ids", d.probe_scene_ids);
  c.probe_views_per_scene = j.value("probe_views_per_scene", d.probe_views_per_scene);
  c.probe_iters = j.value("probe_iters", d.probe_iters);
  c.sim = j.contains("sim") ? j.at("sim").get<SimConfig>() : d.sim;
}

void to_json(Json& j, const ProbeResult& p) {
  j = Json{{"task", p.task},         {"train_views", p.train_views}, {"eval_views", p.eval_views},
           {"classes", p.classes},   {"accuracy", p.accuracy},       {"random_init_accuracy", p.random_init_accuracy},
           {"majority_rate", p.majority_rate}};
}

void to_json(Json& j, const EncoderPretrainReport& r) {
  j = Json{{"config", r.config},
           {"encoder_scene_ids", r.encoder_scene_ids},
           {"train_views", r.train_views},
           {"probe_views", r.probe_views},
           {"rgb_loss", r.rgb_loss},
           {"depth_loss", r.depth_loss},
           {"blocked_rate", r.blocked_rate},
           {"probes", r.probes},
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
  const ViewSet train = render_views(glbs, cfg, cfg.views_per_scene, "encoder views", check_house);
  ViewSet probe;
  if (!cfg.probe_scene_ids.empty()) {
    std::vector<std::string> probe_glbs;
    for (const auto& id : cfg.probe_scene_ids) probe_glbs.push_back((fs::path(cfg.probe_scenes_dir) / id).string());
    probe = render_views(probe_glbs, cfg, cfg.probe_views_per_scene, "probe views");
  }
  rep.seconds_render = seconds_since(t0);
  rep.train_views = train.n;
  rep.probe_views = probe.n;
  rep.blocked_rate =
      static_cast<double>(std::count(train.blocked.begin(), train.blocked.end(), 1)) / static_cast<double>(train.n);

  // (d) Training. Both networks start from seeded weights; the untrained copies are the probe's baseline.
  t0 = Clock::now();
  const int64_t room_classes = static_cast<int64_t>(encoder_room_types().size());
  const uint64_t rgb_seed = hash_combine(cfg.seed, hash_string("rgb encoder"));
  const uint64_t depth_seed = hash_combine(cfg.seed, hash_string("depth encoder"));
  auto rgb = make_encoder(3, cfg.rgb_dim, cfg.width, rgb_seed);
  Heads rgb_heads(cfg.rgb_dim, kVspCategories, room_classes);
  auto depth = make_encoder(1, cfg.depth_dim, cfg.width, depth_seed);
  Heads depth_heads(cfg.depth_dim, cfg.depth_bins, 1);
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
    for (int epoch = 0; epoch < cfg.epochs; ++epoch) {
      std::vector<int64_t> order(static_cast<size_t>(train.n));
      for (int64_t i = 0; i < train.n; ++i) order[static_cast<size_t>(i)] = i;
      Rng rng = Rng::derive(cfg.seed, "encoder batches", static_cast<uint64_t>(epoch));
      rng.shuffle(order);
      double rgb_sum = 0, depth_sum = 0;
      for (int64_t b = 0; b < batches; ++b) {
        const int64_t lo = b * cfg.batch, hi = std::min(train.n, lo + cfg.batch);
        auto idx = torch::from_blob(order.data() + lo, {hi - lo}, torch::kInt64).clone();

        rgb_opt.zero_grad();
        auto fr = rgb->module()->forward(rgb_batch(train, idx));
        auto rgb_loss =
            F::binary_cross_entropy_with_logits(rgb_heads.first->forward(fr),
                                                float_rows(train.presence, train.n, kVspCategories, idx)) +
            F::cross_entropy(rgb_heads.second->forward(fr), long_rows(train.room, idx));
        rgb_loss.backward();
        rgb_opt.step();

        depth_opt.zero_grad();
        auto fd = depth->module()->forward(depth_batch(train, idx));
        // Free space as a soft BCE target keeps both depth terms on the scale of a classification loss.
        auto depth_loss =
            F::binary_cross_entropy_with_logits(depth_heads.first->forward(fd),
                                                float_rows(train.free_space, train.n, cfg.depth_bins, idx)) +
            F::binary_cross_entropy_with_logits(depth_heads.second->forward(fd).squeeze(1),
                                                long_rows(train.blocked, idx).to(torch::kFloat32));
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

  // (e) Linear probes on frozen features: fit on encoder-scene views, score on the probe scenes.
  t0 = Clock::now();
  if (probe.n > 0) {
    auto rgb0 = make_encoder(3, cfg.rgb_dim, cfg.width, rgb_seed);
    auto depth0 = make_encoder(1, cfg.depth_dim, cfg.width, depth_seed);
    auto room_tr = torch::tensor(train.room), room_te = torch::tensor(probe.room);
    auto blk_tr = torch::tensor(train.blocked), blk_te = torch::tensor(probe.blocked);
    const uint64_t probe_seed = hash_combine(cfg.seed, hash_string("probe"));
    auto run = [&](const std::string& task, model::CnnImageEncoder& trained, model::CnnImageEncoder& fresh, bool is_rgb,
                   const torch::Tensor& ytr, const torch::Tensor& yte, const std::vector<int64_t>& yte_raw,
                   int64_t classes) {
      ProbeResult p;
      p.task = task;
      p.train_views = train.n, p.eval_views = probe.n, p.classes = classes;
      p.accuracy = probe_accuracy(features(trained, train, is_rgb), ytr, features(trained, probe, is_rgb), yte, classes,
                                  cfg.probe_iters, probe_seed);
      p.random_init_accuracy = probe_accuracy(features(fresh, train, is_rgb), ytr, features(fresh, probe, is_rgb), yte,
                                              classes, cfg.probe_iters, probe_seed);
      p.majority_rate = majority_rate(yte_raw, classes);
      rep.probes.push_back(p);
    };
    run("room_type (rgb)", *rgb, *rgb0, true, room_tr, room_te, probe.room, room_classes);
    run("blocked_ahead (depth)", *depth, *depth0, false, blk_tr, blk_te, probe.blocked, 2);
  }
  rep.seconds_probe = seconds_since(t0);

  // (f) The frozen pair with the report inside, and the report beside it.
  const Json report = rep;
  FrozenEncoders frozen(std::move(rgb), std::move(depth), Json{{"source", "rvinav train encoders"}, {"report", report}});
  frozen.save(out_path);
  write_json(rep.report_path, report, 2);
  return rep;
}

std::string format_probe_table(const EncoderPretrainReport& r) {
  std::string s;
  char line[256];
  if (r.probes.empty()) return "no probe scenes: no linear probe\n";
  std::snprintf(line, sizeof line,
                "linear probe (logistic regression on frozen features): fit on %lld encoder-scene views, "
                "scored on %lld views of %zu probe scenes\n",
                static_cast<long long>(r.train_views), static_cast<long long>(r.probe_views),
                r.config.probe_scene_ids.size());
  s += line;
  std::snprintf(line, sizeof line, "| %-22s | %7s | %8s | %11s | %8s |\n", "task", "classes", "trained", "random init",
                "majority");
  s += line;
  s += "|------------------------|---------|----------|-------------|----------|\n";
  for (const auto& p : r.probes) {
    std::snprintf(line, sizeof line, "| %-22s | %7lld | %8.3f | %11.3f | %8.3f |\n", p.task.c_str(),
                  static_cast<long long>(p.classes), p.accuracy, p.random_init_accuracy, p.majority_rate);
    s += line;
  }
  return s;
}

}  // namespace rvinav
