#pragma once
// Pretraining of the frozen image encoders (DESIGN §6.2) on rvinav's own renders, and the linear probes
// that say whether they learned anything. Single views at random navigable points of a separate set of
// generated "encoder houses" (no episode split uses them), labelled from the renderer and the navmesh
// (train/encoder_views.h: objects, room types, layout; free space, blocked ahead, floor occupancy), train
// an RGB and a depth network with one linear head per target. The probes (train/encoder_probe.h) are
// fitted on encoder-house views and scored on the probe houses (val_unseen's by default).
//
// Two presets: `small` (encoders v0: 16 houses x 150 views, 4 epochs, the 4-layer CNN, the v0 targets;
// kept for the fast pipeline test and for the records measured with it) and `full` (encoders v1, the
// shipped models/encoders-v1.pt: 150 houses, >= 100,000 views, residual networks, every target,
// augmentation, a cosine learning-rate schedule).
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "scene/house_generator.h"
#include "sim/sim_config.h"
#include "train/encoder_probe.h"
#include "train/encoder_views.h"

namespace rvinav {

// The generator settings of the encoder houses: the defaults with seed 1000.
HouseGeneratorConfig default_encoder_houses();

struct EncoderPretrainConfig {
  std::string scenes_dir = "data/scene_datasets/synth_encoders";  // the encoder houses (generated if absent)
  int num_scenes = 16;
  HouseGeneratorConfig house = default_encoder_houses();  // seed 1000: not the episode sets' seed 0
  uint64_t first_house = 900000;     // house indices (ids synth_<index>) far from the episode sets' 0, 1, ...
  int views_per_scene = 150;         // training views per encoder house
  int epochs = 4;
  int batch = 64;
  double lr = 2e-3;
  double weight_decay = 1e-4;
  uint64_t seed = 0;                 // views, initial weights, batch order, probe
  int64_t rgb_dim = 256, depth_dim = 128;
  std::string arch = "conv4";        // CnnEncoderOptions::arch of both encoders: conv4 | resnet
  int64_t width = 32;                // CnnEncoderOptions::width of the RGB encoder (and of depth when depth_width is 0)
  int64_t depth_width = 0;           // of the depth encoder; 0: `width`
  int depth_bins = 8;                // image-column bins of the free-space target
  double blocked_distance = 0.5;     // metres straight ahead for the blocked class
  bool full_targets = false;         // also view room, layout (RGB) and floor occupancy (depth)
  bool augment = false;              // colour/brightness jitter and vertical shifts at batch time
  double height_jitter = 0;          // metres: camera height nominal ± U(0, jitter) per rendered view
  int max_shift_px = 0;              // vertical image shift of up to this many pixels (a small pitch change)
  bool cosine_lr = false;            // lr decays from `lr` to 0 over the run (cosine); otherwise constant
  // Scale of the object-presence BCE (a mean over the 40 categories, most of them absent: ~0.1 beside the
  // room and layout cross-entropies' ~1, so at 1 presence gets the smallest share of the gradient) and of
  // the blocked-ahead BCE (one term beside free space and occupancy).
  double presence_weight = 1.0;
  double blocked_weight = 1.0;
  std::string probe_scenes_dir = "data/scene_datasets";  // probe_scene_ids are relative to it
  std::vector<std::string> probe_scene_ids;  // e.g. "synth/synth_000001/synth_000001.glb"; empty: no probe
  int probe_views_per_scene = 150;
  int probe_iters = 300;             // full-batch optimiser steps of each logistic regression
  int64_t probe_fit_views = 0;       // encoder-house views the probes are fitted on, evenly spread (0: all)
  int place_pairs_per_scene = 0;     // place-retrieval panorama pairs per probe house (0: no retrieval probe)
  double place_radius = 0.5;         // metres: a pair within it is the same place
  SimConfig sim;                     // camera (view size, HFOV, max depth) and navmesh settings

  // Throws Error naming `source` and the field when a value is out of range.
  void validate(const std::string& source = "encoders") const;
};
void to_json(Json& j, const EncoderPretrainConfig& c);
void from_json(const Json& j, EncoderPretrainConfig& c);  // missing keys keep their defaults

// The settings of a preset (`small` or `full`) over the defaults; Error naming the preset otherwise.
// scenes_dir, probe_* locations and sim are left as they are.
void apply_encoder_preset(EncoderPretrainConfig& c, const std::string& preset);

struct EncoderPretrainReport {
  EncoderPretrainConfig config;
  std::vector<std::string> encoder_scene_ids;
  int64_t train_views = 0, probe_views = 0, fit_views = 0;
  std::vector<double> rgb_loss, depth_loss;  // mean training loss per epoch
  double blocked_rate = 0;                   // share of blocked training views
  std::vector<ProbeResult> probes;           // empty when no probe scenes were given
  std::string weights_fingerprint;           // FrozenEncoders::weights_fingerprint() of what was saved
  double seconds_render = 0, seconds_train = 0, seconds_probe = 0;
  std::string encoders_path, report_path;
};
void to_json(Json& j, const EncoderPretrainReport& r);

// The distinct scene_ids of a VLN-CE episode file (sorted), e.g. data/datasets/r2r_synth/val_unseen/
// val_unseen.json.gz. Errors name the file.
std::vector<std::string> episode_split_scene_ids(const std::string& episodes_path);

// Generates the encoder houses (when <scenes_dir> lacks them), renders and labels the views, trains both
// encoders (progress bar), runs the probe, saves the FrozenEncoders (report in info()) to `out_path` and the
// report JSON beside it (<out_path without extension>.report.json). Deterministic for a given config and
// thread count. Uses num_threads() for rendering and LibTorch.
EncoderPretrainReport run_encoder_pretraining(const EncoderPretrainConfig& cfg, const std::string& out_path);

// The probe table printed by `rvinav train encoders`.
std::string format_probe_table(const EncoderPretrainReport& r);

}  // namespace rvinav
