#include "model/isr_policy.h"

#include "core/error.h"
#include "model/step_packing.h"

namespace rvinav::model {

IsrPolicy::IsrPolicy(const PolicyOptions& o) : Policy(o) {
  const int64_t ffn = static_cast<int64_t>(o.ffn_mult) * o.d;
  obs_enc_ = register_module("obs_enc", ObservationEncoder(observation_options()));
  isr_ = register_module("isr", Isr(IsrOptions{o.d, o.grid_h, o.grid_w, o.layers, o.heads, ffn, o.dropout,
                                               o.grid_pos_scale}));
  vi_ = register_module("vi", ViHeads(ViHeadsOptions{o.d, o.rgb_dim, o.z_dim}));
  sli_ = register_module("sli", SliDecoder(SliDecoderOptions{o.d, o.grid_h, o.grid_w, o.map_size, o.map_classes,
                                                             o.map_decoder == "conv"}));
  vsp_ = register_module("vsp", VspHeads(VspHeadsOptions{o.d, o.vsp_categories}));
  text_ = register_module("text", InstructionEncoder(InstructionEncoderOptions{
                                      o.d, o.vocab_size, o.max_instruction_len, o.layers, o.heads, ffn, o.dropout,
                                      o.word_position == "sinusoidal"}));
  fusion_ = register_module("fusion", Fusion(FusionOptions{o.d, o.layers, o.heads, ffn, o.dropout,
                                                           o.fusion == "both_ways"}));
  action_ = register_module("action", ActionHead(ActionHeadOptions{o.d, o.heads, ffn, o.dropout,
                                                                   waypoint_space() ? 0 : action_space_->num_actions(),
                                                                   o.decision_context == "words"}));
  if (waypoint_space())
    candidates_ = register_module("candidates", CandidateScorer(CandidateScorerOptions{o.d, o.heads, ffn, o.dropout, true}));
  progress_ = register_module("progress", ProgressTracker(ProgressTrackerOptions{o.d, o.progress_position, o.progress_head, o.progress_weights}));
  pa_ = register_module("pa", PositionAlignHead(PositionAlignHeadOptions{o.d, o.max_instruction_len}));
}

void IsrPolicy::reset(const torch::Tensor& instruction) {
  torch::NoGradGuard no_grad;
  auto [tokens, pad] = prepare_instruction(instruction);
  batch_ = tokens.size(0);
  pad_ = pad;
  prepared_ = fusion_->prepare(text_->forward(tokens, pad), pad);
  m_ = isr_->initial(batch_).contiguous();
  reset_rows(batch_);
}

StepOutput IsrPolicy::act(const StepObservation& obs_in) {
  if (!m_.defined()) fail("policy", "", "act", "reset() must be called before act()");
  torch::NoGradGuard no_grad;
  auto obs = prepare_step(obs_in);
  auto tokens = obs_enc_->forward(obs.rgb, obs.depth, obs.view_heading, obs.pose, previous(obs), row_steps());
  auto m = isr_->forward(m_, tokens, torch::Tensor()).first;
  StepOutput out;
  torch::Tensor scene;
  auto fused = fusion_->forward(prepared_, pad_, m, &out.affinity, both_ways() ? tokens : torch::Tensor(),
                                both_ways() ? &scene : nullptr);
  out.logits = decide(fused, pad_, m, tokens, scene, obs.view_heading, obs.candidates, obs.candidate_mask);
  std::tie(out.word_weights, out.progress) = progress_->forward(fused, pad_);
  // The SLI decoder reads M^t and feeds nothing back, so decoding it changes no other output. Without L_Map
  // the head is untrained and its argmax would mean nothing: no map then.
  if (obs.decode_map && loss_enabled(options_.loss, "map")) out.map = sli_->forward(m).argmax(1);  // [B, H, W]
  m_ = keep_inactive(obs.active, m, m_);
  advance_rows(obs.active);
  return out;
}

std::vector<int64_t> IsrPolicy::state_sizes() const {
  return {m_.defined() ? m_.numel() : 0, prepared_.defined() ? prepared_.numel() : 0,
          pad_.defined() ? pad_.numel() : 0};
}

torch::Tensor IsrPolicy::decide(const torch::Tensor& fused, const torch::Tensor& pad, const torch::Tensor& grids,
                                const torch::Tensor& obs, const torch::Tensor& scene, const torch::Tensor& view_heading,
                                const torch::Tensor& candidates, const torch::Tensor& mask) {
  const int64_t hw = grids.size(1), n_o = obs.size(1);
  // both_ways: the language-aware grids and o^t, and the state token (pose + previous action, o^t's last
  // token) as the query.
  auto g = both_ways() ? scene.narrow(1, 0, hw) : grids;
  auto o = both_ways() ? scene.narrow(1, hw, n_o) : obs;
  auto query = both_ways() ? o.select(1, n_o - 1) : torch::Tensor();
  if (!waypoint_space()) return action_->forward(fused, pad, g, o, query);
  auto h = action_->decision(fused, pad, g, o, query);
  auto [ctx, block] = action_->context(fused, pad, g, o);
  // Candidate tokens from the raw view tokens of o^t: where each candidate points, before language.
  return candidates_->forward(h, obs.narrow(1, 0, n_o - 1), view_heading, candidates, mask, ctx, block);
}

torch::Tensor IsrPolicy::fuse_by_trajectory(const torch::Tensor& prepared, const torch::Tensor& pad,
                                            const torch::Tensor& grids, const StepPacking& pk,
                                            torch::Tensor* affinity, const torch::Tensor& obs, torch::Tensor* scene) {
  // The words are the queries of every fusion layer, and a batch is padded to its longest instruction
  // (20–52 tokens as generated): fused per trajectory, each step attends with its own words only. Needs
  // the real words to be a prefix (they are: tokens, then <pad>; vision_only keeps position 0).
  const int64_t B = prepared.size(0), L = prepared.size(1), d = prepared.size(2);
  auto words = (~pad).sum(1).to(torch::kCPU);
  auto prefix = torch::arange(L, words.options()).view({1, L}) < words.view({B, 1});
  if (!torch::equal(prefix, (~pad).to(torch::kCPU))) {  // not a prefix: fuse with the padded words
    return fusion_->forward(prepared.index_select(0, pk.row), pad.index_select(0, pk.row), grids, affinity, obs,
                            scene);
  }
  const auto steps = grids.index_select(0, pk.by_trajectory).split_with_sizes(pk.lengths, 0);
  const auto obs_steps = obs.defined() ? obs.index_select(0, pk.by_trajectory).split_with_sizes(pk.lengths, 0)
                                       : std::vector<torch::Tensor>{};
  std::vector<torch::Tensor> fused, aff, scenes;
  for (int64_t b = 0; b < B; ++b) {
    const int64_t n = pk.lengths[static_cast<size_t>(b)], w = words[b].item<int64_t>();
    if (n == 0) continue;
    auto x = prepared[b].narrow(0, 0, w).unsqueeze(0).expand({n, w, d});
    torch::Tensor a, sc;
    auto f = fusion_->forward(x, torch::zeros({n, w}, pad.options()), steps[static_cast<size_t>(b)], &a,
                              obs.defined() ? obs_steps[static_cast<size_t>(b)] : torch::Tensor(),
                              scene ? &sc : nullptr);
    if (scene) scenes.push_back(sc);
    fused.push_back(torch::constant_pad_nd(f, {0, 0, 0, L - w}));        // [n, L, d]
    aff.push_back(torch::constant_pad_nd(a, {0, 0, 0, L - w}));          // [n, L, hw]
  }
  if (affinity) *affinity = torch::cat(aff, 0).index_select(0, pk.from_trajectory);
  if (scene) *scene = torch::cat(scenes, 0).index_select(0, pk.from_trajectory);
  return torch::cat(fused, 0).index_select(0, pk.from_trajectory);
}

BatchOutput IsrPolicy::forward_batch(const TrajectoryBatch& batch_in) {
  auto b = prepare_batch(batch_in);
  const auto& lo = options_.loss;
  const int64_t B = b.batch_size(), T = b.steps(), K = b.views(), d = options_.d;
  auto [tokens, pad] = prepare_instruction(b.instruction);
  const int64_t L = tokens.size(1);
  BatchOutput out;
  out.word_pad = pad;

  // Only the real steps are computed (packed: a batch is as long as its longest trajectory, and the rest is
  // padding the losses mask away). Packing is step-major with the longest trajectories first, so the
  // trajectories still running at step t are the first running[t] rows of step t's block.
  const StepPacking pk = pack_steps(b.step_mask);
  auto real = [&](const torch::Tensor& x) { return x.flatten(0, 1).index_select(0, pk.flat); };
  auto lopt = torch::TensorOptions().dtype(torch::kLong).device(device_);
  auto step = torch::arange(T, lopt).view({1, T}).expand({B, T}).reshape({B * T}).index_select(0, pk.flat);
  auto obs = obs_enc_->forward(real(b.rgb), real(b.depth), real(b.view_heading), real(b.pose),
                               real(previous(b)), step);  // [N, K + 1, d]

  const bool vi_on = loss_enabled(lo, "con") || loss_enabled(lo, "kl");
  torch::Tensor query_tokens;
  if (vi_on) {
    out.query_step = query_steps(b);
    auto qpose = b.pose.gather(1, out.query_step.unsqueeze(-1).expand({B, T, 4}));  // [B, T, 4]
    query_tokens = vi_->query_token(real(qpose)).unsqueeze(1);                       // [N, 1, d]
  }

  // The recursion: only this loop is sequential; every head below runs on all N steps at once. The state
  // is narrowed to the running prefix, not gathered; split (one backward op) rather than a narrow per step,
  // whose backward would write a zero tensor of the whole [N, ...] input T times per update. The query mask
  // is the same at every step.
  std::vector<int64_t> sizes;
  for (int64_t n : pk.running)
    if (n > 0) sizes.push_back(n);
  const auto obs_steps = obs.split_with_sizes(sizes, 0);
  const auto query_steps_in = vi_on ? query_tokens.split_with_sizes(sizes, 0) : std::vector<torch::Tensor>{};
  const auto mask = vi_on ? isr_->block_mask(K + 1, 1, device_) : torch::Tensor();
  auto m = isr_->initial(B);
  std::vector<torch::Tensor> ms, qs;
  ms.reserve(sizes.size());
  for (size_t t = 0; t < sizes.size(); ++t) {
    if (options_.truncation > 0 && t > 0 && t % static_cast<size_t>(options_.truncation) == 0) m = m.detach();
    m = m.narrow(0, 0, sizes[t]);
    auto q = vi_on ? query_steps_in[t] : torch::Tensor();
    auto [mt, qo] = isr_->forward(m, obs_steps[t], q, mask);
    m = mt;
    ms.push_back(mt);
    if (vi_on) qs.push_back(qo.squeeze(1));
  }
  auto grids = torch::cat(ms, 0);  // [N, hw, d], packed like obs

  auto words = text_->forward(tokens, pad);
  auto prepared = fusion_->prepare(words, pad);  // [B, L, d]
  auto pad_real = pad.index_select(0, pk.row);
  torch::Tensor affinity, scene;
  auto fused = fuse_by_trajectory(prepared, pad, grids, pk, &affinity, both_ways() ? obs : torch::Tensor(),
                                  both_ways() ? &scene : nullptr);
  torch::Tensor cand_view, cands, cand_mask;
  if (waypoint_space()) {
    cand_view = real(b.view_heading);
    cands = real(b.candidates);
    cand_mask = real(b.candidate_mask);
  }
  out.action_logits = unpack_steps(decide(fused, pad_real, grids, obs, scene, cand_view, cands, cand_mask), pk);
  out.affinity = unpack_steps(affinity, pk);
  if (!is_training()) {
    out.grids = unpack_steps(grids, pk);
    out.text_words = words;
  }
  auto [w, p] = progress_->forward(fused, pad_real);
  out.word_weights = unpack_steps(w, pk);
  out.progress = unpack_steps(p, pk);

  if (loss_enabled(lo, "map")) {
    out.map_logits = sli_->forward(grids).unsqueeze(0);  // [1, N, C, H, W]
    out.real_steps = pk.flat;
  }
  if (loss_enabled(lo, "sem")) {
    auto [pres, area] = vsp_->forward(obs.narrow(1, 0, K));
    out.vsp_presence = unpack_steps(pres, pk);
    out.vsp_area = unpack_steps(area, pk);
  }
  if (vi_on) {
    if (!b.pano_rgb.defined()) fail("batch", "", "pano_rgb", "needed by the VI losses");
    out.vq = unpack_steps(vi_->predict(torch::cat(qs, 0)), pk);  // [B, T, d]
    out.v_pano = vi_->project_panorama(b.pano_rgb);  // [B, T, d]
    if (loss_enabled(lo, "kl")) {
      auto v_target = out.v_pano.gather(1, out.query_step.unsqueeze(-1).expand({B, T, d}));
      auto prior = vi_->prior(out.vq);
      auto post = vi_->posterior(out.vq, v_target);
      // z ~ q while training (reparameterised), z ~ p at inference (DESIGN §6.4).
      const auto& g = is_training() ? post : prior;
      auto z = g.mu + torch::randn_like(g.mu) * torch::exp(0.5 * g.logvar);
      out.v_hat = vi_->imagine(out.vq, z);
      out.prior_mu = prior.mu;
      out.prior_logvar = prior.logvar;
      out.post_mu = post.mu;
      out.post_logvar = post.logvar;
    }
  }
  const bool pa_on = loss_enabled(lo, "pa"), sa_on = loss_enabled(lo, "sa");
  if (pa_on || sa_on) {
    // m̃ from the raw grids M^t (vision only, DESIGN §6.9), not the language-aware ones; under `all` every
    // grid, so that no word decides what m̄ holds.
    auto m_bar = options_.alg_select == "all"
                     ? grids.mean(1)
                     : selected_grid_mean(affinity, grids, pad_real, options_.alg_select == "straight_through");  // [N, d]
    out.m_bar = unpack_steps(m_bar, pk);
    if (pa_on) out.pa_logits = unpack_steps(pa_->forward(m_bar, L), pk);
    if (sa_on) out.fused_words = unpack_steps(fused, pk);
    if (sa_on && lo.sa_negatives == "batch") out.text_words = words;
  }
  return out;
}

}  // namespace rvinav::model
