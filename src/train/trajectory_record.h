#pragma once
// One collected trajectory (DESIGN §6, issue "training pipeline"): per step the frozen-encoder features of
// every view, pose, previous / expert / executed action, the egocentric semantic map target, VSP labels,
// progress target and the pooled panorama feature; per episode the instruction tokens, their component
// labels and the sub-instruction alignment. Torch-free (features are fp16 bit patterns) so that the store
// and its tests compile fast; train/batch_builder turns records into model::TrajectoryBatch.
// A record serialises to a versioned binary blob with a CRC32: a truncated or corrupt blob is an Error
// naming the record, never a crash.
#include <cstdint>
#include <string>
#include <vector>

namespace rvinav {

struct TrajectoryRecord {
  // Version 1: the low-level space (still written for it, so stores made before the waypoint space
  // re-encode byte-identical); version 2 adds the waypoint space's fields. Both are read.
  static constexpr uint32_t kFormatVersion = 2;
  static constexpr int kLowLevel = 0, kWaypoint = 1;
  static constexpr int kCandidates = 5;  // padded candidates per decision (model::kMaxWaypointCandidates)

  std::string key;            // unique in a store: the episode id, "dagger<n>/<episode id>" for DAgger rollouts
  std::string episode_id;     // the dataset episode it came from
  std::string scene_id;
  int task = 0;               // TaskKind as int (0 VLN, 1 ObjectNav)
  int views = 0;              // K
  int rgb_dim = 0, depth_dim = 0;
  int map_size = 0;           // H = W of the ego map target
  int vsp_categories = 0;     // 40
  int steps = 0;              // T (>= 1): low-level actions, or decisions in the waypoint space
  int action_space = kLowLevel;

  std::vector<uint16_t> rgb;           // [T, K, rgb_dim] fp16 bits
  std::vector<uint16_t> depth;         // [T, K, depth_dim] fp16 bits
  std::vector<float> view_heading;     // [T, K] radians relative to the agent's heading
  std::vector<float> pose;             // [T, 4] (x, y, sin θ, cos θ) start-relative
  std::vector<float> position;         // [T, 2] planar start-relative position, metres
  std::vector<int8_t> prev_action;     // [T] −1 at step 0
  std::vector<int8_t> expert_action;   // [T] the expert's action from the agent's state (the label)
  std::vector<int8_t> taken_action;    // [T] the action executed (differs from the label under DAgger)
  // Waypoint space only (actions above: 0 STOP, 1 + i candidate i; DESIGN §4a).
  std::vector<float> prev_move;        // [T, 4] sin, cos of the executed turn, metres moved, STOP flag (0 at step 0)
  std::vector<float> candidates;       // [T, kCandidates, 2] relative heading (rad), distance (m); padding 0
  std::vector<uint8_t> candidate_count;  // [T] real candidates, <= kCandidates
  std::vector<int8_t> ego_map;         // [T, H, W] mpcat40 index 0..40, −1 = never observed
  std::vector<uint8_t> vsp_presence;   // [T, K, vsp_categories] 0/1 (category c + 1 at index c)
  std::vector<uint16_t> vsp_area;      // [T, K, vsp_categories] fp16 bits, fraction of the view's pixels
  std::vector<float> progress;         // [T] clip(d(pos_t) / d0, 0, 1)
  std::vector<uint16_t> pano_rgb;      // [T, rgb_dim] fp16 bits, mean of the K views' RGB features
  std::vector<int32_t> instruction;    // [L] token ids without padding
  std::vector<uint8_t> components;     // [L] Component per token (lang/component.h)
  std::vector<int32_t> sub_instructions;  // 4 per span: token_start, token_end, step_start, step_end

  // Throws Error naming `source`, the key and the first field whose size disagrees with the dimensions.
  void validate(const std::string& source = "trajectory") const;
};

std::string encode_record(const TrajectoryRecord& r);
// Throws Error naming `source` (the store file), the record key and what is wrong (bad magic, format
// version, truncated field, CRC mismatch, inconsistent sizes).
TrajectoryRecord decode_record(const std::string& bytes, const std::string& source, const std::string& key);

}  // namespace rvinav
