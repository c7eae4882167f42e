#include "train/encoder_pretraining.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/json_io.h"
#include "scene/house_set.h"
#include "scene/mpcat40.h"
#include "sim/scene_model.h"
#include "test_support.h"
#include "train/frozen_encoders.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;

// Small houses, few views, one epoch, narrow networks: the whole pipeline in a few seconds.
EncoderPretrainConfig tiny_config(const fs::path& root) {
  EncoderPretrainConfig c;
  c.scenes_dir = (root / "synth_encoders").string();
  c.num_scenes = 2;
  c.house.min_rooms = c.house.max_rooms = 3;
  c.views_per_scene = 24;
  c.epochs = 1;
  c.batch = 16;
  c.width = 8;
  c.rgb_dim = 32;
  c.depth_dim = 16;
  c.probe_views_per_scene = 16;
  c.probe_iters = 30;
  c.seed = 5;
  // One probe house generated with another seed into its own folder, as val_unseen scenes would be.
  HouseGeneratorConfig probe_house = c.house;
  probe_house.seed = 77;
  generate_house_set(HouseGenerator(probe_house), (root / "probe").string(), 0, 1);
  c.probe_scenes_dir = root.string();
  c.probe_scene_ids = {"probe/synth_000000/synth_000000.glb"};
  return c;
}

std::pair<torch::Tensor, torch::Tensor> features_of(const FrozenEncoders& enc, const fs::path& root) {
  auto model = SceneModel::load((root / "probe" / "synth_000000" / "synth_000000.glb").string(), SimConfig{});
  Rng rng(3);
  Vec3 p = model->navmesh().random_point(rng);
  Panorama pano = model->renderer().render_panorama(p, 0.3, CameraSpec{}, 3, RenderFlags{});
  return enc.encode({&pano});
}

TEST(EncoderPretraining, TrainsProbesSavesAndIsDeterministic) {
  const fs::path root = test::scratch_dir("enc_pretrain");
  const EncoderPretrainConfig cfg = tiny_config(root);
  const std::string out_a = (root / "a" / "encoders.pt").string();
  EncoderPretrainReport r = run_encoder_pretraining(cfg, out_a);

  EXPECT_EQ(r.train_views, 48);
  EXPECT_EQ(r.probe_views, 16);
  ASSERT_EQ(r.encoder_scene_ids.size(), 2u);
  EXPECT_EQ(r.encoder_scene_ids[0], "synth_900000");
  EXPECT_TRUE(fs::exists(fs::path(cfg.scenes_dir) / "synth_900001" / "synth_900001.glb"));
  ASSERT_EQ(r.rgb_loss.size(), 1u);
  EXPECT_GT(r.rgb_loss[0], 0.0);
  // The v0 targets: room type, object presence, blocked ahead, free space (no view room, no retrieval).
  ASSERT_EQ(r.probes.size(), 4u);
  EXPECT_EQ(r.probes[0].task, "room_type (rgb)");
  EXPECT_EQ(r.probes[0].classes, static_cast<int64_t>(encoder_room_types().size()));
  EXPECT_TRUE(r.probes[0].ceiling.has_value());
  EXPECT_EQ(r.probes[1].metric, "mAP");
  EXPECT_EQ(r.probes[2].classes, 2);
  EXPECT_EQ(r.probes[3].metric, "R2");
  {  // the mAP's classes one by one: their mean is the mAP, each named by its mpcat40 category
    const auto& rows = r.probes[1].per_class;
    ASSERT_FALSE(rows.empty());
    double mean = 0;
    for (const auto& c : rows) {
      EXPECT_TRUE(mpcat40_index(c.name).has_value()) << c.name;
      EXPECT_GT(c.prevalence, 0.0) << c.name;
      EXPECT_LT(c.prevalence, 1.0) << c.name;
      mean += c.trained / static_cast<double>(rows.size());
    }
    EXPECT_NEAR(mean, r.probes[1].trained, 1e-9);
    for (size_t k = 0; k < r.probes.size(); ++k)
      if (k != 1) EXPECT_TRUE(r.probes[k].per_class.empty()) << r.probes[k].task;
  }
  for (const auto& p : r.probes) {
    EXPECT_TRUE(std::isfinite(p.trained) && std::isfinite(p.random_init) && std::isfinite(p.baseline)) << p.task;
    if (p.metric != "R2") {
      EXPECT_GT(p.baseline, 0.0) << p.task;  // at least one probe view has some class
      EXPECT_LE(p.baseline, 1.0) << p.task;
    }
    EXPECT_EQ(p.eval_views, 16);
    EXPECT_EQ(p.train_views, 48);
  }

  // The encoders load, carry the report, and the report JSON lies beside them.
  FrozenEncoders a = FrozenEncoders::load(out_a);
  EXPECT_EQ(a.rgb_dim(), 32);
  EXPECT_EQ(a.depth_dim(), 16);
  ASSERT_TRUE(a.info().contains("report"));
  EXPECT_EQ(a.info()["report"]["probes"].size(), 4u);
  EXPECT_EQ(a.info()["report"]["weights_fingerprint"], a.weights_fingerprint());
  EXPECT_EQ(r.report_path, (root / "a" / "encoders.report.json").string());
  Json rep = read_json(r.report_path);
  EXPECT_EQ(rep["train_views"], 48);
  EXPECT_EQ(rep["probes"][1]["per_class"].size(), r.probes[1].per_class.size());
  EXPECT_EQ(rep["config"].get<EncoderPretrainConfig>().views_per_scene, 24);

  // Same seed (and the houses now already on disk): identical weights, hence identical features.
  const std::string out_b = (root / "b" / "encoders.pt").string();
  EncoderPretrainReport r2 = run_encoder_pretraining(cfg, out_b);
  EXPECT_EQ(r2.rgb_loss, r.rgb_loss);
  EXPECT_EQ(r2.probes[0].trained, r.probes[0].trained);
  FrozenEncoders b = FrozenEncoders::load(out_b);
  auto fa = features_of(a, root), fb = features_of(b, root);
  EXPECT_TRUE(torch::equal(fa.first, fb.first));
  EXPECT_TRUE(torch::equal(fa.second, fb.second));

  // Another seed trains other weights (so the equality above is not vacuous).
  EncoderPretrainConfig other = cfg;
  other.seed = 6;
  other.probe_scene_ids.clear();
  const std::string out_c = (root / "c" / "encoders.pt").string();
  EncoderPretrainReport r3 = run_encoder_pretraining(other, out_c);
  EXPECT_TRUE(r3.probes.empty());
  auto fc = features_of(FrozenEncoders::load(out_c), root);
  EXPECT_FALSE(torch::equal(fa.first, fc.first));

  // Houses generated with other settings in the same folder are refused, not silently used.
  EncoderPretrainConfig stale = other;
  stale.house.seed = 123;
  try {
    run_encoder_pretraining(stale, (root / "d" / "encoders.pt").string());
    ADD_FAILURE() << "no error for houses of another generator config";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("other settings"), std::string::npos) << e.what();
  }
}

// The full preset's machinery at a toy size: residual networks, every target, augmentation, the cosine
// schedule and the place-retrieval probe.
TEST(EncoderPretraining, FullTargetsTrainResidualNetworksAndProbeEverything) {
  const fs::path root = test::scratch_dir("enc_pretrain_full");
  EncoderPretrainConfig cfg = tiny_config(root);
  cfg.arch = "resnet";
  cfg.depth_width = 4;
  cfg.depth_bins = 16;
  cfg.full_targets = true;
  cfg.augment = true;
  cfg.height_jitter = 0.1;
  cfg.max_shift_px = 3;
  cfg.cosine_lr = true;
  cfg.place_pairs_per_scene = 6;
  cfg.probe_fit_views = 40;
  EncoderPretrainReport r = run_encoder_pretraining(cfg, (root / "e" / "encoders.pt").string());
  EXPECT_EQ(r.fit_views, 40);
  std::vector<std::string> tasks;
  for (const auto& p : r.probes) {
    tasks.push_back(p.task);
    EXPECT_TRUE(std::isfinite(p.trained) && std::isfinite(p.random_init)) << p.task;
  }
  EXPECT_EQ(tasks, (std::vector<std::string>{"room_type (rgb)", "view_room_type (rgb)", "object_presence (rgb)",
                                             "blocked_ahead (depth)", "free_space (depth)",
                                             "place_retrieval (rgb+depth)"}));
  const ProbeResult& place = r.probes.back();
  EXPECT_EQ(place.metric, "AUC");
  EXPECT_EQ(place.eval_views, 6 * 2 * 12);  // 6 pairs of 12-view panoramas in the one probe house
  ASSERT_TRUE(place.ceiling.has_value());
  EXPECT_GE(place.trained, 0.0);
  EXPECT_LE(place.trained, 1.0);
  FrozenEncoders e = FrozenEncoders::load((root / "e" / "encoders.pt").string());
  EXPECT_EQ(e.info()["report"]["config"]["arch"], "resnet");
  auto f = features_of(e, root);
  EXPECT_EQ(f.first.size(2), 32);
  EXPECT_EQ(f.second.size(2), 16);
}

// A learnable toy set: the probe scores views of the very houses the encoders were trained on (other
// points of them: the probe's poses have their own seed), so a network that learned its targets must beat
// its own initial weights and the constant guess there. The depth targets are held to it; at this size
// the RGB probes do not separate from random init (room type 0.78 vs 0.78, object mAP 0.41 vs 0.41: issue
// 19's finding at scale), so for RGB only its loss must fall. Fails when training does not move the
// weights (tried with lr 1e-8: trained == random init at every probe, three checks fail), with scrambled
// targets, or when the probe scores the untrained copy.
TEST(EncoderPretraining, OnTheHousesItLearnedFromTrainedDepthFeaturesBeatRandomInitAndTheConstantGuess) {
  const fs::path root = test::scratch_dir("enc_pretrain_toy");
  EncoderPretrainConfig c = tiny_config(root);
  c.num_scenes = 3;
  c.views_per_scene = 160;
  c.epochs = 4;
  c.probe_views_per_scene = 60;
  c.probe_iters = 200;
  c.probe_scenes_dir = c.scenes_dir;
  c.probe_scene_ids = {"synth_900000/synth_900000.glb", "synth_900001/synth_900001.glb",
                       "synth_900002/synth_900002.glb"};
  const EncoderPretrainReport r = run_encoder_pretraining(c, (root / "t" / "encoders.pt").string());
  ASSERT_EQ(r.probes.size(), 4u);
  for (const ProbeResult& p : r.probes)
    std::printf("%-24s trained %.3f  random init %.3f  %s %.3f\n", p.task.c_str(), p.trained, p.random_init,
                p.baseline_name.c_str(), p.baseline);
  const ProbeResult& blocked = r.probes[2];  // accuracy; measured 0.878 vs 0.811 random init, 0.817 majority
  ASSERT_EQ(blocked.task, "blocked_ahead (depth)");
  EXPECT_GT(blocked.trained, blocked.random_init + 0.03);
  EXPECT_GT(blocked.trained, blocked.baseline + 0.03);
  const ProbeResult& free_space = r.probes[3];  // R2; measured 0.562 vs 0.483 random init, 0.003 train mean
  ASSERT_EQ(free_space.task, "free_space (depth)");
  EXPECT_GT(free_space.trained, free_space.random_init + 0.03);
  EXPECT_GT(free_space.trained, free_space.baseline + 0.3);
  ASSERT_EQ(r.rgb_loss.size(), 4u);
  EXPECT_LT(r.rgb_loss.back(), r.rgb_loss.front());
  EXPECT_LT(r.depth_loss.back(), r.depth_loss.front());
}

TEST(EncoderPretraining, PresetsAreTheV0DefaultsAndTheShippedV1) {
  EncoderPretrainConfig small;
  small.scenes_dir = "x";
  apply_encoder_preset(small, "small");
  EncoderPretrainConfig d;
  d.scenes_dir = "x";
  EXPECT_EQ(Json(small), Json(d));  // `small` reproduces encoders v0's settings exactly
  EncoderPretrainConfig full = d;
  apply_encoder_preset(full, "full");
  EXPECT_GE(static_cast<int64_t>(full.num_scenes) * full.views_per_scene, 100000);
  EXPECT_GE(full.num_scenes, 150);
  EXPECT_GE(full.depth_bins, 16);
  EXPECT_EQ(full.arch, "resnet");
  EXPECT_TRUE(full.full_targets && full.augment);
  EXPECT_EQ(full.scenes_dir, "x");
  EXPECT_NO_THROW(full.validate());
  EXPECT_THROW(apply_encoder_preset(full, "huge"), Error);
  // v2: full with only the epochs and the two loss scales changed (the shipped models/encoders-v2.pt).
  EncoderPretrainConfig v2 = d, v1 = d;
  apply_encoder_preset(v2, "v2");
  apply_encoder_preset(v1, "full");
  EXPECT_EQ(v2.epochs, 6);
  EXPECT_EQ(v2.presence_weight, 5.0);
  EXPECT_EQ(v2.blocked_weight, 3.0);
  v2.epochs = v1.epochs, v2.presence_weight = v1.presence_weight, v2.blocked_weight = v1.blocked_weight;
  EXPECT_EQ(Json(v2), Json(v1));
}

TEST(EncoderPretraining, ConfigValidatesAndRoundTripsThroughJson) {
  EncoderPretrainConfig c;
  c.views_per_scene = 7;
  c.house.seed = 42;
  c.probe_scene_ids = {"synth/x/x.glb"};
  EncoderPretrainConfig back = Json(c).get<EncoderPretrainConfig>();
  EXPECT_EQ(Json(back), Json(c));
  EXPECT_EQ(Json::object().get<EncoderPretrainConfig>().num_scenes, EncoderPretrainConfig{}.num_scenes);
  EXPECT_NO_THROW(c.validate());
  c.epochs = -1;
  try {
    c.validate("enc");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("epochs"), std::string::npos) << e.what();
  }
}

TEST(EncoderPretraining, RoomTypesEndWithOther) {
  const auto& t = encoder_room_types();
  ASSERT_GE(t.size(), 5u);
  EXPECT_EQ(t.back(), "other");
  EXPECT_EQ(t.front(), "living room");
}

}  // namespace
}  // namespace rvinav
