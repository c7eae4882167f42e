#include "model/synthetic_batch.h"

#include <cmath>

namespace rvinav::model {

TrajectoryBatch synthetic_batch(const PolicyOptions& o, const SyntheticBatchSpec& s) {
  torch::manual_seed(s.seed);
  const int64_t B = s.batch, T = s.steps, K = s.views, H = o.map_size, C = o.map_classes, cats = o.vsp_categories;
  const int64_t L = std::min<int64_t>(s.max_words, o.max_instruction_len);
  TrajectoryBatch b;
  b.rgb = torch::randn({B, T, K, o.rgb_dim});
  b.depth = torch::rand({B, T, K, o.depth_dim});
  auto view_angles = torch::arange(K, torch::kFloat32) * (2.0 * M_PI / static_cast<double>(K));
  b.view_heading = view_angles.view({1, 1, K}).expand({B, T, K}).clone();
  b.expert_action = torch::randint(1, 4, {B, T}, torch::kLong);
  auto len = torch::randint(s.min_steps, s.steps + 1, {B}, torch::kLong);
  auto t = torch::arange(T, torch::kLong).view({1, T});
  b.step_mask = t < len.view({B, 1});
  for (int64_t i = 0; i < B; ++i) b.expert_action[i][len[i].item<int64_t>() - 1] = 0;  // ends with STOP

  // Poses follow the expert's actions (forward 0.25 m, turns 15°), start-relative.
  auto pose = torch::zeros({B, T, 4});
  auto position = torch::zeros({B, T, 2});
  auto acts = b.expert_action.accessor<int64_t, 2>();
  auto pa = pose.accessor<float, 3>();
  auto pp = position.accessor<float, 3>();
  for (int64_t i = 0; i < B; ++i) {
    double x = 0, y = 0, th = 0;
    for (int64_t j = 0; j < T; ++j) {
      pa[i][j][0] = static_cast<float>(x);
      pa[i][j][1] = static_cast<float>(y);
      pa[i][j][2] = static_cast<float>(std::sin(th));
      pa[i][j][3] = static_cast<float>(std::cos(th));
      pp[i][j][0] = static_cast<float>(x);
      pp[i][j][1] = static_cast<float>(y);
      if (acts[i][j] == 1) {
        x += 0.25 * std::cos(th);
        y += 0.25 * std::sin(th);
      } else if (acts[i][j] == 2) {
        th += M_PI / 12;
      } else if (acts[i][j] == 3) {
        th -= M_PI / 12;
      }
    }
  }
  b.pose = pose;
  b.position = position;
  b.prev_action = torch::cat({torch::full({B, 1}, -1, torch::kLong), b.expert_action.narrow(1, 0, T - 1)}, 1);
  b.ego_map = torch::randint(-1, C, {B, T, H, H}, torch::kLong);
  b.vsp_presence = (torch::rand({B, T, K, cats}) < 0.2).to(torch::kFloat32);
  b.vsp_area = torch::rand({B, T, K, cats}) * 0.3 * b.vsp_presence;
  b.progress = (1.0 - t.to(torch::kFloat32) / len.view({B, 1}).to(torch::kFloat32)).clamp(0, 1).expand({B, T}).clone();
  b.pano_rgb = b.rgb.mean(2);

  auto words = torch::randint(s.min_words, std::max(s.min_words, L) + 1, {B}, torch::kLong).clamp_max(L);
  auto pos = torch::arange(L, torch::kLong).view({1, L});
  auto valid = pos < words.view({B, 1});
  b.instruction = torch::randint(2, o.vocab_size, {B, L}, torch::kLong) * valid.to(torch::kLong);
  // Each word gets exactly one of the five components.
  auto comp = torch::randint(0, 5, {B, L}, torch::kLong);
  auto label = [&](int64_t c) { return ((comp == c) & valid).to(torch::kFloat32); };
  b.label_landmark = label(0);
  b.label_scene = label(1);
  b.label_action = label(2);
  b.label_orientation = label(3);
  b.label_other = label(4);
  // Three sub-instructions per episode: its words and its steps in thirds, in order.
  auto third = [](const torch::Tensor& n, const torch::Tensor& at) {  // [B] counts, [1, X] indices → [B, X] part
    return (at * 3 / n.view({-1, 1}).clamp_min(1)).clamp_max(2);
  };
  auto word_part = third(words, pos).masked_fill(~valid, -1);                             // [B, L]
  auto step_part = third(len, torch::arange(T, torch::kLong).view({1, T})).masked_fill(~b.step_mask, -2);  // [B, T]
  auto in_span = step_part.unsqueeze(2) == word_part.unsqueeze(1);  // [B, T, L]
  auto at = torch::arange(L, torch::kLong).view({1, 1, L});
  auto start = torch::where(in_span, at, torch::full_like(at, L)).amin(-1);
  auto end = torch::where(in_span, at + 1, torch::zeros_like(at)).amax(-1);
  auto covered = in_span.any(-1);
  b.span_bounds = torch::stack({start * covered, end * covered}, -1);  // [B, T, 2], (0, 0) where none
  if (o.action_space == "waypoint") add_synthetic_waypoints(b);
  return b;
}

void add_synthetic_waypoints(TrajectoryBatch& b) {
  const int64_t B = b.batch_size(), T = b.steps(), C = kMaxWaypointCandidates;
  auto count = torch::randint(0, C + 1, {B, T}, torch::kLong);
  b.candidate_mask = torch::arange(C, torch::kLong).view({1, 1, C}) < count.unsqueeze(-1);
  auto heading = (torch::rand({B, T, C}) * 2 - 1) * M_PI;
  auto distance = 0.5 + torch::rand({B, T, C}) * 2.5;
  b.candidates = (torch::stack({heading, distance}, -1) * b.candidate_mask.unsqueeze(-1)).contiguous();
  // The label: STOP or a real candidate; every trajectory ends with STOP.
  b.expert_action = (torch::rand({B, T}) * (count + 1).to(torch::kFloat32)).floor().to(torch::kLong).clamp_max(count);
  auto len = b.step_mask.sum(1);
  for (int64_t i = 0; i < B; ++i) b.expert_action[i][len[i].item<int64_t>() - 1] = 0;
  auto turn = (torch::rand({B, T}) * 2 - 1) * M_PI;
  b.prev_move = torch::stack({torch::sin(turn), torch::cos(turn), torch::rand({B, T}) * 3, torch::zeros({B, T})}, -1);
  b.prev_move.select(1, 0).zero_();
}

StepObservation step_of(const TrajectoryBatch& b, int64_t t) {
  StepObservation o{b.rgb.select(1, t), b.depth.select(1, t), b.view_heading.select(1, t), b.pose.select(1, t),
                    b.prev_action.defined() ? b.prev_action.select(1, t) : torch::Tensor()};
  if (b.prev_move.defined()) o.prev_move = b.prev_move.select(1, t);
  if (b.candidates.defined()) {
    o.candidates = b.candidates.select(1, t);
    o.candidate_mask = b.candidate_mask.select(1, t);
  }
  return o;
}

}  // namespace rvinav::model
