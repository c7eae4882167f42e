#pragma once
// Pretraining of the frozen image encoders (DESIGN §6.2) on rvinav's own renders, and the linear probe that
// says whether they learned anything. Single 64x64 views at random navigable points of a separate set of
// generated "encoder houses" (no episode split uses them) are labelled from the renderer and the navmesh:
//   RGB:   presence of each mpcat40 category 1..40 in the view (BCE) and the type of the room the camera
//          stands in (CE over encoder_room_types());
//   depth: free space ahead, i.e. per image-column bin the z-depth of the nearest obstacle point (a depth
//          pixel 0.1-1.8 m above the floor), / max_depth (regression), and whether the agent is blocked
//          within `blocked_distance` metres straight ahead (the navmesh's sliding move stops short; BCE).
// The probe is a logistic regression on the frozen features, fitted on encoder-scene views and scored on
// views of the probe scenes (val_unseen's by default): room type from RGB features, blocked-ahead from
// depth features, next to the majority-class rate and the same probe on randomly initialised encoders.
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "scene/house_generator.h"
#include "sim/sim_config.h"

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
  int64_t width = 32;                // CnnEncoderOptions::width of both encoders
  int depth_bins = 8;                // image-column bins of the free-space target
  double blocked_distance = 0.5;     // metres straight ahead for the blocked class
  std::string probe_scenes_dir = "data/scene_datasets";  // probe_scene_ids are relative to it
  std::vector<std::string> probe_scene_ids;  // e.g. "synth/synth_000001/synth_000001.glb"; empty: no probe
  int probe_views_per_scene = 150;
  int probe_iters = 300;             // full-batch optimiser steps of each logistic regression
  SimConfig sim;                     // camera (view size, HFOV, max depth) and navmesh settings

  // Throws Error naming `source` and the field when a value is out of range.
  void validate(const std::string& source = "encoders") const;
};
void to_json(Json& j, const EncoderPretrainConfig& c);
void from_json(const Json& j, EncoderPretrainConfig& c);  // missing keys keep their defaults

// One linear probe: accuracy on the probe views of the trained and of the random-init encoder's features,
// and the share of the most common class among the probe views (what a constant guess can reach).
struct ProbeResult {
  std::string task;          // "room_type (rgb)" | "blocked_ahead (depth)"
  int64_t train_views = 0, eval_views = 0;
  int64_t classes = 0;
  double accuracy = 0;       // [0, 1]
  double random_init_accuracy = 0;
  double majority_rate = 0;
};
void to_json(Json& j, const ProbeResult& p);

struct EncoderPretrainReport {
  EncoderPretrainConfig config;
  std::vector<std::string> encoder_scene_ids;
  int64_t train_views = 0, probe_views = 0;
  std::vector<double> rgb_loss, depth_loss;  // mean training loss per epoch
  double blocked_rate = 0;                   // share of blocked training views
  std::vector<ProbeResult> probes;           // empty when no probe scenes were given
  double seconds_render = 0, seconds_train = 0, seconds_probe = 0;
  std::string encoders_path, report_path;
};
void to_json(Json& j, const EncoderPretrainReport& r);

// The room-type classes of the RGB target: the house generator's room types, then "other" (unknown types
// of other datasets and points outside every room polygon).
const std::vector<std::string>& encoder_room_types();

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
