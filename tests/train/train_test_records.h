#pragma once
// Synthetic trajectory records and tiny policy options for the training tests (no scenes needed).
#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include "core/rng.h"
#include "model/policy_options.h"
#include "train/trajectory_record.h"
#include "train/trajectory_store.h"

namespace rvinav::test {

constexpr int kViews = 2, kRgb = 16, kDepth = 8, kMap = 8;

// The schema of synthetic_record's trajectories.
inline StoreSchema synthetic_schema() {
  StoreSchema s;
  s.views = kViews;
  s.rgb_dim = kRgb;
  s.depth_dim = kDepth;
  s.map_size = kMap;
  s.vsp_categories = 40;
  return s;
}

// fp16 bit pattern of a value in [-2, 2] on a 1/256 grid (exact in half precision), or NaN.
inline uint16_t half_bits(double v) {
  if (std::isnan(v)) return 0x7E00;
  // Sign, exponent and mantissa of a value with few significant bits: via float's bits.
  float f = static_cast<float>(std::round(v * 256) / 256);
  uint32_t u;
  std::memcpy(&u, &f, 4);
  uint32_t sign = (u >> 16) & 0x8000u;
  int exp = static_cast<int>((u >> 23) & 0xFF) - 127 + 15;
  uint32_t mant = (u >> 13) & 0x3FFu;
  if ((u & 0x7FFFFFFFu) == 0 || exp <= 0) return static_cast<uint16_t>(sign);
  return static_cast<uint16_t>(sign | (static_cast<uint32_t>(exp) << 10) | mant);
}

// A trajectory of `steps` steps whose expert walks forward and stops; `nan` puts a NaN into its features.
inline TrajectoryRecord synthetic_record(const std::string& key, int steps, uint64_t seed, bool nan = false) {
  Rng rng = Rng::derive(seed, "record", std::hash<std::string>{}(key));
  TrajectoryRecord r;
  r.key = r.episode_id = key;
  r.scene_id = "synthetic";
  r.views = kViews;
  r.rgb_dim = kRgb;
  r.depth_dim = kDepth;
  r.map_size = kMap;
  r.vsp_categories = 40;
  r.steps = steps;
  for (int t = 0; t < steps; ++t) {
    int a = t + 1 == steps ? 0 : (t % 5 == 4 ? 2 : 1);
    r.expert_action.push_back(static_cast<int8_t>(a));
    r.taken_action.push_back(static_cast<int8_t>(a));
    r.prev_action.push_back(static_cast<int8_t>(t == 0 ? -1 : r.expert_action[static_cast<size_t>(t - 1)]));
    for (int i = 0; i < kViews * kRgb; ++i) r.rgb.push_back(half_bits(nan && t == 1 ? NAN : rng.uniform(-1, 1)));
    for (int i = 0; i < kViews * kDepth; ++i) r.depth.push_back(half_bits(rng.uniform(0, 1)));
    for (int i = 0; i < kRgb; ++i) r.pano_rgb.push_back(half_bits(rng.uniform(-1, 1)));
    for (int k = 0; k < kViews; ++k) r.view_heading.push_back(static_cast<float>(k * M_PI));
    r.pose.insert(r.pose.end(), {0.25f * t, 0.0f, 0.0f, 1.0f});
    r.position.insert(r.position.end(), {0.25f * t, 0.0f});
    for (int c = 0; c < kMap * kMap; ++c) r.ego_map.push_back(static_cast<int8_t>(rng.uniform_int(-1, 40)));
    for (int i = 0; i < kViews * 40; ++i) {
      bool present = rng.bernoulli(0.2);
      r.vsp_presence.push_back(present ? 1 : 0);
      r.vsp_area.push_back(half_bits(present ? 0.125 : 0.0));
    }
    r.progress.push_back(static_cast<float>(1.0 - static_cast<double>(t) / steps));
  }
  for (int w = 0; w < 9; ++w) {
    r.instruction.push_back(2 + static_cast<int32_t>(rng.uniform_int(0, 90)));
    r.components.push_back(static_cast<uint8_t>(w % 5));
  }
  return r;
}

inline model::PolicyOptions tiny_options() {
  auto o = model::preset_options("tiny");
  o.rgb_dim = kRgb;
  o.depth_dim = kDepth;
  o.map_size = kMap;
  o.batch = 2;
  return o;
}

}  // namespace rvinav::test
