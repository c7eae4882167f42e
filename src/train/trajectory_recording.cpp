#include "train/trajectory_recording.h"

#include <cstring>

#include "core/error.h"
#include "core/geometry.h"
#include "model/action_space.h"
#include "model/batch.h"
#include "lang/decoupler.h"
#include "render/vsp_labels.h"
#include "sim/agent_state.h"
#include "sim/scene_model.h"

namespace rvinav {

namespace {

// Appends the fp16 bit patterns of a float tensor.
void append_half(std::vector<uint16_t>& out, const torch::Tensor& t) {
  auto h = t.to(torch::kHalf).contiguous();
  size_t n = static_cast<size_t>(h.numel());
  size_t at = out.size();
  out.resize(at + n);
  std::memcpy(out.data() + at, h.data_ptr<at::Half>(), n * sizeof(uint16_t));
}

}  // namespace

std::vector<int32_t> unpadded_tokens(const std::vector<int>& tokens) {
  std::vector<int32_t> out;
  for (int t : tokens) {
    if (t == 0) break;
    out.push_back(t);
  }
  return out;
}

std::vector<uint8_t> instruction_components(const EvalEpisode& ep, const std::string& mode) {
  size_t n = unpadded_tokens(ep.instruction_tokens).size();
  std::vector<uint8_t> out(n, static_cast<uint8_t>(Component::kOther));
  if (mode == "other") return out;
  if (mode != "gold" && mode != "parser")
    fail("rollout", "", "labels", "unknown label source '" + mode + "' (gold|parser|other)");
  if (mode == "gold" && !ep.component_labels.empty()) {
    if (ep.component_labels.size() != n)
      fail("", "episode " + ep.episode_id, "info.component_labels",
           std::to_string(ep.component_labels.size()) + " labels for " + std::to_string(n) + " tokens");
    for (size_t i = 0; i < n; ++i) out[i] = static_cast<uint8_t>(ep.component_labels[i]);
    return out;
  }
  // One decoupler per thread: link-grammar state is not thread-safe.
  thread_local Decoupler decoupler;
  Decoupled d = decoupler.decouple(ep.instruction_text);
  // More labels than tokens is a truncated instruction; fewer would leave words silently "other".
  if (d.components.size() < n)
    fail("", "episode " + ep.episode_id, "instruction.instruction_text",
         "the parser labelled " + std::to_string(d.components.size()) + " words of " + std::to_string(n) + " tokens");
  for (size_t i = 0; i < n; ++i) out[i] = static_cast<uint8_t>(d.components[i]);
  return out;
}

TrajectoryRecord start_record(const EvalEpisode& episode, const std::string& key_prefix, const std::string& labels,
                              int views, const FrozenEncoders& encoders, int map_size) {
  TrajectoryRecord r;
  r.key = key_prefix + episode.episode_id;
  r.episode_id = episode.episode_id;
  r.scene_id = episode.scene_id;
  r.task = static_cast<int>(episode.task);
  r.views = views;
  r.rgb_dim = static_cast<int>(encoders.rgb_dim());
  r.depth_dim = static_cast<int>(encoders.depth_dim());
  r.map_size = map_size;
  r.vsp_categories = kVspCategories;
  r.instruction = unpadded_tokens(episode.instruction_tokens);
  r.components = instruction_components(episode, labels);
  return r;
}

void append_observation(TrajectoryRecord& r, EgoMapBuilder& maps, EgoMap& map, const AgentStep& step,
                        const torch::Tensor& rgb, const torch::Tensor& depth, const CameraSpec& camera) {
  const AgentState& st = *step.state;
  // The ego-map and VSP targets come from semantic images: a scan without semantic files has none.
  if (st.scene) require_labels(st.scene->scene(), "trajectory recording (ego-map and VSP targets)");
  const Panorama& pano = step.observation->panorama;
  append_half(r.rgb, rgb);
  append_half(r.depth, depth);
  append_half(r.pano_rgb, rgb.mean(0));
  for (double vh : pano.view_headings) r.view_heading.push_back(static_cast<float>(wrap_angle(vh - st.heading)));
  auto p = st.pose_vector();
  r.pose.insert(r.pose.end(), p.begin(), p.end());
  Pose2 rel = st.relative_pose();
  r.position.push_back(static_cast<float>(rel.x));
  r.position.push_back(static_cast<float>(rel.y));
  maps.observe(pano, st.position, camera);
  maps.map(st.position, st.heading, map);
  for (int16_t c : map.cells) r.ego_map.push_back(static_cast<int8_t>(c));
  for (const Frame& f : pano.views) {
    VspLabels v = vsp_labels(f.semantic);
    std::vector<float> area(kVspCategories);
    for (int c = 0; c < kVspCategories; ++c) {
      r.vsp_presence.push_back(v.present[static_cast<size_t>(c + 1)]);
      area[static_cast<size_t>(c)] = v.fraction[static_cast<size_t>(c + 1)];
    }
    append_half(r.vsp_area, torch::from_blob(area.data(), {kVspCategories}, torch::kFloat));
  }
}

std::vector<float> row_word_weights(const torch::Tensor& weights, int64_t row, const EvalEpisode& episode) {
  const size_t n = std::min(unpadded_tokens(episode.instruction_tokens).size(), static_cast<size_t>(weights.size(1)));
  const auto r = weights[row].contiguous();
  const float* p = r.data_ptr<float>();
  return std::vector<float>(p, p + n);
}

std::vector<int16_t> row_map(const torch::Tensor& maps, int64_t row) {
  const auto r = maps[row].to(torch::kShort).contiguous();
  const int16_t* p = r.data_ptr<int16_t>();
  return std::vector<int16_t>(p, p + r.numel());
}

StepDetailTensors::StepDetailTensors(const model::StepOutput& step) {
  if (step.word_weights.defined()) word_weights = step.word_weights.to(torch::kCPU).to(torch::kFloat);
  if (step.map.defined()) map = step.map.to(torch::kCPU);
}

void StepDetailTensors::copy_row(int64_t row, const EvalEpisode& episode, std::vector<float>& weights_out,
                                 std::vector<int16_t>& map_out) const {
  if (word_weights.defined()) weights_out = row_word_weights(word_weights, row, episode);
  if (map.defined()) map_out = row_map(map, row);
}

bool observe_ego_map(EgoMapBuilder& maps, EgoMap& map, const AgentStep& step, const SimConfig& sim) {
  const AgentState& st = *step.state;
  if (!sim.render_semantic || !step.observation || (st.scene && !st.scene->scene().labelled)) return false;
  maps.observe(step.observation->panorama, st.position, sim.camera);
  maps.map(st.position, st.heading, map);
  return true;
}

Json ego_map_details(const EgoMap& truth, const std::vector<int16_t>& predicted) {
  if (truth.size <= 0 || truth.cells.size() != predicted.size()) return Json();
  return {{"size", truth.size}, {"true", truth.cells}, {"predicted", predicted}};
}

torch::Tensor instruction_batch(const std::vector<const EvalEpisode*>& episodes, int64_t max_len) {
  // Cut to the policy's L: an instruction longer than any seen in training has no position embedding.
  size_t L = 1;
  for (const EvalEpisode* e : episodes) L = std::max(L, unpadded_tokens(e->instruction_tokens).size());
  L = std::min(L, static_cast<size_t>(max_len));
  const int64_t B = static_cast<int64_t>(episodes.size());
  auto instr = torch::zeros({B, static_cast<int64_t>(L)}, torch::kLong);
  for (int64_t b = 0; b < B; ++b) {
    auto tok = unpadded_tokens(episodes[static_cast<size_t>(b)]->instruction_tokens);
    for (size_t i = 0; i < tok.size() && i < L; ++i) instr[b][static_cast<int64_t>(i)] = tok[i];
  }
  return instr;
}

void check_rollout_options(const RolloutOptions& o, bool has_policy, bool has_sink, const SimConfig& sim) {
  if (!has_policy && o.expert_probability < 1)
    fail("rollout", "", "policy", "an agent without a policy must follow the expert (expert_probability = 1)");
  if (o.expert_probability < 0 || o.expert_probability > 1) fail("rollout", "", "expert_probability", "must be in [0, 1]");
  if (o.record && !sim.render_semantic)
    fail("rollout", "", "sim.render_semantic", "recording needs semantic images for the map and VSP targets");
  if (o.record && !has_sink) fail("rollout", "", "sink", "recording needs a sink");
  if (o.batch < 1) fail("rollout", "", "batch", "must be >= 1");
  o.ego_map.validate("rollout.ego_map");
}

model::StepObservation empty_observation(int64_t B, int64_t K, int64_t rgb_dim, int64_t depth_dim, bool waypoint) {
  model::StepObservation obs;
  obs.rgb = torch::zeros({B, K, rgb_dim});
  obs.depth = torch::zeros({B, K, depth_dim});
  obs.view_heading = torch::zeros({B, K});
  obs.pose = torch::zeros({B, 4});
  obs.pose.select(1, 3).fill_(1.0);
  if (!waypoint) {
    obs.prev_action = torch::full({B}, -1, torch::kLong);
    return obs;
  }
  const int64_t C = model::kMaxWaypointCandidates;
  obs.prev_move = torch::zeros({B, 4});
  obs.candidates = torch::zeros({B, C, 2});
  obs.candidate_mask = torch::zeros({B, C}, torch::kBool);
  obs.active = torch::zeros({B}, torch::kBool);
  return obs;
}

void set_observation_row(model::StepObservation& obs, int64_t row, const AgentStep& step, const torch::Tensor& rgb,
                         const torch::Tensor& depth) {
  const AgentState& st = *step.state;
  obs.rgb[row] = rgb;
  obs.depth[row] = depth;
  const auto& vh = step.observation->panorama.view_headings;
  for (size_t v = 0; v < vh.size(); ++v) obs.view_heading[row][static_cast<int64_t>(v)] = wrap_angle(vh[v] - st.heading);
  auto p = st.pose_vector();
  for (int i = 0; i < 4; ++i) obs.pose[row][i] = p[static_cast<size_t>(i)];
}

int pick_action(const torch::Tensor& row, bool sample, Rng& rng) {
  if (!sample) return static_cast<int>(row.argmax().item<int64_t>());
  auto prob = torch::softmax(row, 0);
  std::vector<double> w(static_cast<size_t>(prob.numel()));
  for (size_t a = 0; a < w.size(); ++a) w[a] = prob[static_cast<int64_t>(a)].item<float>();
  return static_cast<int>(rng.weighted(w));
}

}  // namespace rvinav
