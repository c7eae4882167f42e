#include "train/batch_builder.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "lang/component.h"

namespace rvinav {

namespace {

// Copies `src` (n steps of `per_step` elements) into row b of `dst` [B, T, ...].
template <class T>
void copy_steps(torch::Tensor& dst, int64_t b, const std::vector<T>& src, int64_t n, int64_t per_step) {
  auto row = dst[b].view({-1});
  std::memcpy(static_cast<char*>(row.data_ptr()), src.data(), static_cast<size_t>(n * per_step) * sizeof(T));
}

}  // namespace

model::TrajectoryBatch make_trajectory_batch(const std::vector<const TrajectoryRecord*>& records, int max_steps) {
  if (records.empty()) fail("trajectories", "", "batch", "no records");
  const TrajectoryRecord& r0 = *records.front();
  const int64_t B = static_cast<int64_t>(records.size());
  const int64_t K = r0.views, R = r0.rgb_dim, D = r0.depth_dim, H = r0.map_size, C = r0.vsp_categories;
  int64_t T = 0, L = 1;
  for (const TrajectoryRecord* r : records) {
    if (r->views != K || r->rgb_dim != R || r->depth_dim != D || r->map_size != H || r->vsp_categories != C ||
        r->action_space != r0.action_space)
      fail("trajectories", "record " + r->key, "dimensions", "differ from record " + r0.key + " in the same batch");
    int64_t steps = max_steps > 0 ? std::min<int64_t>(r->steps, max_steps) : r->steps;
    T = std::max(T, steps);
    L = std::max<int64_t>(L, static_cast<int64_t>(r->instruction.size()));
  }
  auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  auto f16 = torch::TensorOptions().dtype(torch::kHalf);
  auto i64 = torch::TensorOptions().dtype(torch::kLong);
  model::TrajectoryBatch b;
  b.rgb = torch::zeros({B, T, K, R}, f16);
  b.depth = torch::zeros({B, T, K, D}, f16);
  b.view_heading = torch::zeros({B, T, K}, f32);
  b.pose = torch::zeros({B, T, 4}, f32);
  b.position = torch::zeros({B, T, 2}, f32);
  b.progress = torch::zeros({B, T}, f32);
  b.pano_rgb = torch::zeros({B, T, R}, f16);
  b.vsp_area = torch::zeros({B, T, K, C}, f16);
  auto vsp_presence = torch::zeros({B, T, K, C}, torch::kUInt8);
  auto ego = torch::full({B, T, H, H}, -1, torch::kInt8);
  auto prev = torch::full({B, T}, -1, torch::kInt8);
  auto expert = torch::zeros({B, T}, torch::kInt8);
  b.step_mask = torch::zeros({B, T}, torch::kBool);
  b.instruction = torch::zeros({B, L}, i64);
  auto comp = torch::full({B, L}, -1, i64);
  for (int64_t i = 0; i < B; ++i) {
    const TrajectoryRecord& r = *records[static_cast<size_t>(i)];
    int64_t n = max_steps > 0 ? std::min<int64_t>(r.steps, max_steps) : r.steps;
    copy_steps(b.rgb, i, r.rgb, n, K * R);
    copy_steps(b.depth, i, r.depth, n, K * D);
    copy_steps(b.view_heading, i, r.view_heading, n, K);
    copy_steps(b.pose, i, r.pose, n, 4);
    copy_steps(b.position, i, r.position, n, 2);
    copy_steps(b.progress, i, r.progress, n, 1);
    copy_steps(b.pano_rgb, i, r.pano_rgb, n, R);
    copy_steps(b.vsp_area, i, r.vsp_area, n, K * C);
    copy_steps(vsp_presence, i, r.vsp_presence, n, K * C);
    copy_steps(ego, i, r.ego_map, n, H * H);
    copy_steps(prev, i, r.prev_action, n, 1);
    copy_steps(expert, i, r.expert_action, n, 1);
    b.step_mask[i].narrow(0, 0, n).fill_(true);
    for (size_t w = 0; w < r.instruction.size(); ++w) {
      b.instruction[i][static_cast<int64_t>(w)] = r.instruction[w];
      comp[i][static_cast<int64_t>(w)] = r.components[w];
    }
  }
  b.vsp_presence = vsp_presence.to(torch::kFloat32);
  b.ego_map = ego.to(torch::kLong);
  b.prev_action = prev.to(torch::kLong);
  b.expert_action = expert.to(torch::kLong);
  auto label = [&](Component c) { return (comp == static_cast<int64_t>(c)).to(torch::kFloat32); };
  b.label_landmark = label(Component::kLandmark);
  b.label_scene = label(Component::kScene);
  b.label_action = label(Component::kAction);
  b.label_orientation = label(Component::kOrientation);
  b.label_other = label(Component::kOther);
  // Which words each step's gold sub-instruction holds (token_start, token_end, step_start, step_end per
  // span), as a word range per step: a step two adjacent spans share gets their union.
  b.span_bounds = torch::zeros({B, T, 2}, i64);
  auto bounds = b.span_bounds.accessor<int64_t, 3>();
  for (int64_t i = 0; i < B; ++i) {
    const auto& s = records[static_cast<size_t>(i)]->sub_instructions;
    for (size_t k = 0; k + 3 < s.size(); k += 4) {
      const int64_t t0 = std::max<int64_t>(0, s[k + 2]), t1 = std::min<int64_t>(T, s[k + 3]);
      const int64_t w0 = std::max<int64_t>(0, s[k]), w1 = std::min<int64_t>(L, s[k + 1]);
      if (w1 <= w0) continue;
      for (int64_t t = t0; t < t1; ++t) {
        const bool empty = bounds[i][t][1] <= bounds[i][t][0];
        bounds[i][t][0] = empty ? w0 : std::min(bounds[i][t][0], w0);
        bounds[i][t][1] = empty ? w1 : std::max(bounds[i][t][1], w1);
      }
    }
  }
  if (r0.action_space == TrajectoryRecord::kWaypoint) {
    const int64_t NC = TrajectoryRecord::kCandidates;
    b.prev_move = torch::zeros({B, T, 4}, f32);
    b.candidates = torch::zeros({B, T, NC, 2}, f32);
    auto count = torch::zeros({B, T}, i64);
    for (int64_t i = 0; i < B; ++i) {
      const TrajectoryRecord& r = *records[static_cast<size_t>(i)];
      int64_t n = max_steps > 0 ? std::min<int64_t>(r.steps, max_steps) : r.steps;
      copy_steps(b.prev_move, i, r.prev_move, n, 4);
      copy_steps(b.candidates, i, r.candidates, n, NC * 2);
      for (int64_t t = 0; t < n; ++t) count[i][t] = r.candidate_count[static_cast<size_t>(t)];
    }
    b.candidate_mask = torch::arange(NC, i64).view({1, 1, NC}) < count.unsqueeze(-1);
    b.prev_action = torch::Tensor();  // the waypoint policies read the executed move instead
  }
  return b;
}

}  // namespace rvinav
