#include "model/batch.h"

#include "core/error.h"

namespace rvinav::model {
namespace {

torch::Tensor move(const torch::Tensor& t, const torch::Device& dev, torch::ScalarType type) {
  if (!t.defined()) return t;
  return t.to(dev, type);
}

std::string shape_str(const torch::Tensor& t) {
  std::string s = "[";
  for (int64_t i = 0; i < t.dim(); ++i) s += (i ? ", " : "") + std::to_string(t.size(i));
  return s + "]";
}

}  // namespace

torch::Tensor span_word_mask(const torch::Tensor& span_bounds, int64_t words) {
  auto pos = torch::arange(words, span_bounds.options()).view({1, 1, words});
  auto start = span_bounds.select(-1, 0).unsqueeze(-1), end = span_bounds.select(-1, 1).unsqueeze(-1);
  return ((pos >= start) & (pos < end)).to(torch::kFloat32);
}

TrajectoryBatch TrajectoryBatch::to(const torch::Device& dev) const {
  TrajectoryBatch b;
  const auto f = torch::kFloat32, l = torch::kInt64;
  b.rgb = move(rgb, dev, f);
  b.depth = move(depth, dev, f);
  b.view_heading = move(view_heading, dev, f);
  b.pose = move(pose, dev, f);
  b.prev_action = move(prev_action, dev, l);
  b.prev_move = move(prev_move, dev, f);
  b.candidates = move(candidates, dev, f);
  b.candidate_mask = move(candidate_mask, dev, torch::kBool);
  b.expert_action = move(expert_action, dev, l);
  b.step_mask = move(step_mask, dev, torch::kBool);
  b.ego_map = move(ego_map, dev, l);
  b.vsp_presence = move(vsp_presence, dev, f);
  b.vsp_area = move(vsp_area, dev, f);
  b.progress = move(progress, dev, f);
  b.pano_rgb = move(pano_rgb, dev, f);
  b.position = move(position, dev, f);
  b.instruction = move(instruction, dev, l);
  b.label_landmark = move(label_landmark, dev, f);
  b.label_scene = move(label_scene, dev, f);
  b.label_action = move(label_action, dev, f);
  b.label_orientation = move(label_orientation, dev, f);
  b.label_other = move(label_other, dev, f);
  b.span_bounds = move(span_bounds, dev, l);
  b.query_step = move(query_step, dev, l);
  return b;
}

void validate_batch(const TrajectoryBatch& b, int64_t rgb_dim, int64_t depth_dim, bool need_targets,
                    const std::string& source) {
  auto bad = [&](const char* field, const torch::Tensor& t, const std::string& want) {
    fail(source, "", field, "shape " + (t.defined() ? shape_str(t) : std::string("undefined")) + ", expected " + want);
  };
  if (!b.rgb.defined() || b.rgb.dim() != 4 || b.rgb.size(3) != rgb_dim)
    bad("rgb", b.rgb, "[B, T, K, " + std::to_string(rgb_dim) + "]");
  const int64_t B = b.rgb.size(0), T = b.rgb.size(1), K = b.rgb.size(2);
  auto check = [&](const char* field, const torch::Tensor& t, std::vector<int64_t> want, bool required) {
    if (!t.defined()) {
      if (required) bad(field, t, "a tensor");
      return;
    }
    bool ok = t.dim() == static_cast<int64_t>(want.size());
    for (size_t i = 0; ok && i < want.size(); ++i) ok = want[i] < 0 || t.size(static_cast<int64_t>(i)) == want[i];
    if (!ok) {
      std::string w = "[";
      for (size_t i = 0; i < want.size(); ++i) w += (i ? ", " : "") + (want[i] < 0 ? std::string("*") : std::to_string(want[i]));
      bad(field, t, w + "]");
    }
  };
  check("depth", b.depth, {B, T, K, depth_dim}, true);
  check("view_heading", b.view_heading, {B, T, K}, true);
  check("pose", b.pose, {B, T, 4}, true);
  // Either space's previous-action input: the policy checks that its own one is present.
  check("prev_action", b.prev_action, {B, T}, false);
  check("prev_move", b.prev_move, {B, T, 4}, false);
  check("candidates", b.candidates, {B, T, -1, 2}, false);
  const int64_t C = b.candidates.defined() ? b.candidates.size(2) : -1;
  check("candidate_mask", b.candidate_mask, {B, T, C}, b.candidates.defined());
  check("step_mask", b.step_mask, {B, T}, true);
  check("instruction", b.instruction, {B, -1}, true);
  const int64_t L = b.instruction.size(1);
  check("query_step", b.query_step, {B, T}, false);
  check("expert_action", b.expert_action, {B, T}, need_targets);
  check("ego_map", b.ego_map, {B, T, -1, -1}, false);
  check("vsp_presence", b.vsp_presence, {B, T, K, -1}, false);
  check("vsp_area", b.vsp_area, {B, T, K, -1}, false);
  check("progress", b.progress, {B, T}, false);
  check("pano_rgb", b.pano_rgb, {B, T, rgb_dim}, false);
  check("position", b.position, {B, T, 2}, false);
  check("label_landmark", b.label_landmark, {B, L}, false);
  check("label_scene", b.label_scene, {B, L}, false);
  check("label_action", b.label_action, {B, L}, false);
  check("label_orientation", b.label_orientation, {B, L}, false);
  check("label_other", b.label_other, {B, L}, false);
  check("span_bounds", b.span_bounds, {B, T, 2}, false);
}

}  // namespace rvinav::model
