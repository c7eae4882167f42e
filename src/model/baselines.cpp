#include "model/baselines.h"

#include "core/error.h"

namespace rvinav::model {
namespace {

torch::Tensor batch_steps(int64_t B, int64_t T, const torch::Device& dev) {
  return torch::arange(T, torch::TensorOptions().dtype(torch::kLong).device(dev)).view({1, T}).expand({B, T}).reshape({B * T});
}

// o^t tokens for all steps of a batch: [B, T, K+1, d]; `prev` is the policy's previous-action input.
torch::Tensor encode_batch(ObservationEncoder& enc, const TrajectoryBatch& b, const torch::Tensor& prev, int64_t d,
                           const torch::Device& dev) {
  const int64_t B = b.batch_size(), T = b.steps(), K = b.views();
  return enc->forward(b.rgb.reshape({B * T, K, -1}), b.depth.reshape({B * T, K, -1}), b.view_heading.reshape({B * T, K}),
                      b.pose.reshape({B * T, 4}), prev.flatten(0, 1), batch_steps(B, T, dev))
      .view({B, T, K + 1, d});
}

// The candidate scorer of a baseline (waypoint space): its state alone ranks the candidate tokens.
CandidateScorer baseline_scorer(const PolicyOptions& o) {
  return CandidateScorer(CandidateScorerOptions{o.d, o.heads, static_cast<int64_t>(o.ffn_mult) * o.d, o.dropout, false});
}

// Waypoint-space logits over every step of a batch: state [B, T, d], tokens [B, T, K+1, d] → [B, T, 1 + C].
torch::Tensor score_batch(CandidateScorer& scorer, const torch::Tensor& state, const torch::Tensor& tokens,
                          const TrajectoryBatch& b) {
  const int64_t B = state.size(0), T = state.size(1), K = tokens.size(2) - 1;
  return scorer->forward(state.flatten(0, 1), tokens.narrow(2, 0, K).flatten(0, 1), b.view_heading.flatten(0, 1),
                         b.candidates.flatten(0, 1), b.candidate_mask.flatten(0, 1))
      .view({B, T, -1});
}

void need_reset(const torch::Tensor& t) {
  if (!t.defined()) fail("policy", "", "act", "reset() must be called before act()");
}

}  // namespace

// ---------------------------------------------------------------------------------------------- Seq2Seq

Seq2SeqPolicy::Seq2SeqPolicy(const PolicyOptions& o) : Policy(o) {
  const int64_t d = o.d, A = action_space_->num_actions();
  obs_enc_ = register_module("obs_enc", ObservationEncoder(observation_options()));
  embed_ = register_module("embed", torch::nn::Embedding(torch::nn::EmbeddingOptions(o.vocab_size, d).padding_idx(0)));
  text_ = register_module("text", torch::nn::GRU(torch::nn::GRUOptions(d, d).batch_first(true)));
  cell_ = register_module("cell", torch::nn::GRUCell(torch::nn::GRUCellOptions(2 * d, d)));
  if (waypoint_space()) candidates_ = register_module("candidates", baseline_scorer(o));
  else logits_ = register_module("logits", torch::nn::Linear(d, A));
  progress_ = register_module("progress", torch::nn::Linear(d, 1));
}

torch::Tensor Seq2SeqPolicy::encode(const torch::Tensor& tokens, const torch::Tensor& pad) {
  auto out = std::get<0>(text_->forward(embed_->forward(tokens)));  // [B, L, d]
  // Pads follow the words, so the state after the last word is the instruction encoding.
  auto last = ((~pad).sum(1) - 1).clamp_min(0);
  return out.gather(1, last.view({-1, 1, 1}).expand({-1, 1, out.size(2)})).squeeze(1);
}

void Seq2SeqPolicy::reset(const torch::Tensor& instruction) {
  torch::NoGradGuard g;
  auto [tokens, pad] = prepare_instruction(instruction);
  batch_ = tokens.size(0);
  instr_ = encode(tokens, pad);
  h_ = torch::zeros({batch_, options_.d}, instr_.options());
  reset_rows(batch_);
}

StepOutput Seq2SeqPolicy::act(const StepObservation& obs_in) {
  need_reset(h_);
  torch::NoGradGuard g;
  auto o = prepare_step(obs_in);
  auto tok = obs_enc_->forward(o.rgb, o.depth, o.view_heading, o.pose, previous(o), row_steps());
  auto h = cell_->forward(torch::cat({tok.mean(1), instr_}, -1), h_);
  const int64_t K = tok.size(1) - 1;
  auto logits = waypoint_space() ? candidates_->forward(h, tok.narrow(1, 0, K), o.view_heading, o.candidates,
                                                        o.candidate_mask)
                                 : logits_->forward(h);
  h_ = keep_inactive(o.active, h, h_);
  advance_rows(o.active);
  return {logits, torch::sigmoid(progress_->forward(h).squeeze(-1)), {}};
}

BatchOutput Seq2SeqPolicy::forward_batch(const TrajectoryBatch& batch) {
  auto b = prepare_batch(batch);
  const int64_t B = b.batch_size(), T = b.steps(), d = options_.d;
  auto [tokens, pad] = prepare_instruction(b.instruction);
  auto instr = encode(tokens, pad);
  auto tokens_all = encode_batch(obs_enc_, b, previous(b), d, device_);  // [B, T, K+1, d]
  auto obs = tokens_all.mean(2);                                          // [B, T, d]
  auto h = torch::zeros({B, d}, instr.options());
  std::vector<torch::Tensor> hs;
  for (int64_t t = 0; t < T; ++t) {
    if (options_.truncation > 0 && t > 0 && t % options_.truncation == 0) h = h.detach();
    h = cell_->forward(torch::cat({obs.select(1, t), instr}, -1), h);
    hs.push_back(h);
  }
  auto H = torch::stack(hs, 1);
  BatchOutput out;
  out.word_pad = pad;
  out.action_logits = waypoint_space() ? score_batch(candidates_, H, tokens_all, b) : logits_->forward(H);
  out.progress = torch::sigmoid(progress_->forward(H).squeeze(-1));
  return out;
}

std::vector<int64_t> Seq2SeqPolicy::state_sizes() const {
  return {instr_.defined() ? instr_.numel() : 0, h_.defined() ? h_.numel() : 0};
}

// ---------------------------------------------------------------------------------------------- CMA

CmaPolicy::CmaPolicy(const PolicyOptions& o) : Policy(o) {
  const int64_t d = o.d, A = action_space_->num_actions();
  if (d % 2 != 0) fail("", "model", "d", "CMA needs an even d (bidirectional text GRU)");
  obs_enc_ = register_module("obs_enc", ObservationEncoder(observation_options()));
  embed_ = register_module("embed", torch::nn::Embedding(torch::nn::EmbeddingOptions(o.vocab_size, d).padding_idx(0)));
  text_ = register_module("text", torch::nn::GRU(torch::nn::GRUOptions(d, d / 2).batch_first(true).bidirectional(true)));
  state_cell_ = register_module("state_cell", torch::nn::GRUCell(torch::nn::GRUCellOptions(2 * d, d)));
  second_cell_ = register_module("second_cell", torch::nn::GRUCell(torch::nn::GRUCellOptions(4 * d, d)));
  text_attn_ = register_module("text_attn", Attention(d, o.heads, o.dropout));
  visual_attn_ = register_module("visual_attn", Attention(d, o.heads, o.dropout));
  if (waypoint_space()) candidates_ = register_module("candidates", baseline_scorer(o));
  else logits_ = register_module("logits", torch::nn::Linear(d, A));
  progress_ = register_module("progress", torch::nn::Linear(2 * d, 1));
}

std::pair<torch::Tensor, torch::Tensor> CmaPolicy::step(const torch::Tensor& obs, const torch::Tensor& words,
                                                        const torch::Tensor& pad, torch::Tensor& h1,
                                                        torch::Tensor& h2, const torch::Tensor& view_heading,
                                                        const torch::Tensor& candidates, const torch::Tensor& mask) {
  const int64_t K = obs.size(1) - 1;
  auto views = obs.narrow(1, 0, K);
  auto state = obs.select(1, K);
  h1 = state_cell_->forward(torch::cat({views.mean(1), state}, -1), h1);
  auto t_ctx = text_attn_->forward(h1.unsqueeze(1), words, key_block(pad)).squeeze(1);
  auto v_ctx = visual_attn_->forward(t_ctx.unsqueeze(1), views, torch::Tensor()).squeeze(1);
  h2 = second_cell_->forward(torch::cat({h1, t_ctx, v_ctx, state}, -1), h2);
  auto logits = waypoint_space() ? candidates_->forward(h2, views, view_heading, candidates, mask) : logits_->forward(h2);
  return {logits, torch::sigmoid(progress_->forward(torch::cat({h2, t_ctx}, -1)).squeeze(-1))};
}

void CmaPolicy::reset(const torch::Tensor& instruction) {
  torch::NoGradGuard g;
  auto [tokens, pad] = prepare_instruction(instruction);
  batch_ = tokens.size(0);
  pad_ = pad;
  words_ = std::get<0>(text_->forward(embed_->forward(tokens)));
  h1_ = torch::zeros({batch_, options_.d}, words_.options());
  h2_ = torch::zeros_like(h1_);
  reset_rows(batch_);
}

StepOutput CmaPolicy::act(const StepObservation& obs_in) {
  need_reset(h1_);
  torch::NoGradGuard g;
  auto o = prepare_step(obs_in);
  auto tok = obs_enc_->forward(o.rgb, o.depth, o.view_heading, o.pose, previous(o), row_steps());
  auto h1 = h1_, h2 = h2_;
  auto [logits, progress] = step(tok, words_, pad_, h1, h2, o.view_heading, o.candidates, o.candidate_mask);
  h1_ = keep_inactive(o.active, h1, h1_);
  h2_ = keep_inactive(o.active, h2, h2_);
  advance_rows(o.active);
  return {logits, progress, {}};
}

BatchOutput CmaPolicy::forward_batch(const TrajectoryBatch& batch) {
  auto b = prepare_batch(batch);
  const int64_t B = b.batch_size(), T = b.steps(), d = options_.d;
  auto [tokens, pad] = prepare_instruction(b.instruction);
  auto words = std::get<0>(text_->forward(embed_->forward(tokens)));
  auto obs = encode_batch(obs_enc_, b, previous(b), d, device_);
  auto h1 = torch::zeros({B, d}, words.options()), h2 = torch::zeros({B, d}, words.options());
  std::vector<torch::Tensor> ls, ps;
  for (int64_t t = 0; t < T; ++t) {
    if (options_.truncation > 0 && t > 0 && t % options_.truncation == 0) {
      h1 = h1.detach();
      h2 = h2.detach();
    }
    auto [l, p] = waypoint_space() ? step(obs.select(1, t), words, pad, h1, h2, b.view_heading.select(1, t),
                                          b.candidates.select(1, t), b.candidate_mask.select(1, t))
                                   : step(obs.select(1, t), words, pad, h1, h2);
    ls.push_back(l);
    ps.push_back(p);
  }
  BatchOutput out;
  out.word_pad = pad;
  out.action_logits = torch::stack(ls, 1);
  out.progress = torch::stack(ps, 1);
  return out;
}

std::vector<int64_t> CmaPolicy::state_sizes() const {
  auto n = [](const torch::Tensor& t) { return t.defined() ? t.numel() : int64_t{0}; };
  return {n(words_), n(pad_), n(h1_), n(h2_)};
}

// ---------------------------------------------------------------------------------------------- history

HistoryLayerImpl::HistoryLayerImpl(int64_t d, int64_t heads, int64_t ffn, double dropout) {
  ln1_ = register_module("ln1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  ln2_ = register_module("ln2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  self_ = register_module("self", Attention(d, heads, dropout));
  ffn_ = register_module("ffn", Mlp(d, ffn, d));
  cross_ = register_module("cross", CrossLayer(d, heads, ffn, dropout));
  drop_ = register_module("drop", Dropout(dropout));
}

torch::Tensor HistoryLayerImpl::forward(const torch::Tensor& x, const torch::Tensor& words, const torch::Tensor& pad) {
  const int64_t T = x.size(1);
  auto causal = torch::ones({T, T}, torch::TensorOptions().dtype(torch::kBool).device(x.device())).triu(1);
  auto h = ln1_->forward(x);
  auto y = x + drop_->forward(self_->forward(h, h, causal));
  y = y + drop_->forward(ffn_->forward(ln2_->forward(y)));
  return cross_->forward(y, words, key_block(pad));
}

torch::Tensor HistoryLayerImpl::forward_last(const torch::Tensor& history, const torch::Tensor& words,
                                             const torch::Tensor& pad, const torch::Tensor& hidden) {
  const int64_t t = history.size(1) - 1;
  auto h = ln1_->forward(history);
  auto x = history.narrow(1, t, 1);
  auto y = x + drop_->forward(self_->forward(h.narrow(1, t, 1), h, hidden));
  y = y + drop_->forward(ffn_->forward(ln2_->forward(y)));
  return cross_->forward(y, words, key_block(pad));
}

HistoryPolicy::HistoryPolicy(const PolicyOptions& o) : Policy(o) {
  const int64_t d = o.d, A = action_space_->num_actions(), ffn = static_cast<int64_t>(o.ffn_mult) * d;
  obs_enc_ = register_module("obs_enc", ObservationEncoder(observation_options()));
  token_ = register_module("token", torch::nn::Linear(d, d));
  text_ = register_module("text", InstructionEncoder(InstructionEncoderOptions{d, o.vocab_size, o.max_instruction_len,
                                                                               o.layers, o.heads, ffn, o.dropout}));
  layers_ = register_module("layers", torch::nn::ModuleList());
  for (int i = 0; i < o.layers; ++i) layers_->push_back(HistoryLayer(d, o.heads, ffn, o.dropout));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  if (waypoint_space()) candidates_ = register_module("candidates", baseline_scorer(o));
  else logits_ = register_module("logits", torch::nn::Linear(d, A));
  progress_ = register_module("progress", torch::nn::Linear(d, 1));
}

void HistoryPolicy::reset(const torch::Tensor& instruction) {
  torch::NoGradGuard g;
  auto [tokens, pad] = prepare_instruction(instruction);
  batch_ = tokens.size(0);
  pad_ = pad;
  words_ = text_->forward(tokens, pad);
  cache_.assign(layers_->size(), torch::Tensor());
  valid_ = torch::Tensor();
  reset_rows(batch_);
}

StepOutput HistoryPolicy::act(const StepObservation& obs_in) {
  need_reset(words_);
  torch::NoGradGuard g;
  auto o = prepare_step(obs_in);
  auto tok = obs_enc_->forward(o.rgb, o.depth, o.view_heading, o.pose, previous(o), row_steps());
  auto x = token_->forward(tok.mean(1)).unsqueeze(1);  // [B, 1, d]
  // Rows that do not act now append a history entry too (one tensor for the batch), hidden from every
  // later step's attention. Only tracked once some row has waited: with every row acting there is no mask.
  torch::Tensor hidden;
  if (o.active.defined() || valid_.defined()) {
    const auto bool_opts = torch::TensorOptions().dtype(torch::kBool).device(device_);
    auto acting = (o.active.defined() ? o.active : torch::ones({batch_}, bool_opts)).unsqueeze(1);
    const int64_t past = !cache_.empty() && cache_.front().defined() ? cache_.front().size(1) : 0;
    if (!valid_.defined()) valid_ = torch::ones({batch_, past}, bool_opts);  // every earlier step acted
    valid_ = torch::cat({valid_, acting}, 1);  // [B, t+1]
    // The newest entry stays visible to its own row, so that no row attends to nothing (NaN would reach the
    // cache and, through zero weights times NaN, the rows that act later).
    hidden = (~valid_).clone();
    hidden.select(1, hidden.size(1) - 1).fill_(false);
    hidden = hidden.unsqueeze(1);  // [B, 1, t+1]
  }
  for (size_t l = 0; l < layers_->size(); ++l) {
    cache_[l] = cache_[l].defined() ? torch::cat({cache_[l], x}, 1) : x;
    x = layers_[l]->as<HistoryLayerImpl>()->forward_last(cache_[l], words_, pad_, hidden);
  }
  auto h = norm_->forward(x.squeeze(1));
  advance_rows(o.active);
  const int64_t K = tok.size(1) - 1;
  auto logits = waypoint_space() ? candidates_->forward(h, tok.narrow(1, 0, K), o.view_heading, o.candidates,
                                                        o.candidate_mask)
                                 : logits_->forward(h);
  return {logits, torch::sigmoid(progress_->forward(h).squeeze(-1)), {}};
}

BatchOutput HistoryPolicy::forward_batch(const TrajectoryBatch& batch) {
  auto b = prepare_batch(batch);
  const int64_t d = options_.d;
  auto [tokens, pad] = prepare_instruction(b.instruction);
  auto words = text_->forward(tokens, pad);
  auto tokens_all = encode_batch(obs_enc_, b, previous(b), d, device_);  // [B, T, K+1, d]
  auto x = token_->forward(tokens_all.mean(2));                           // [B, T, d]
  for (auto& layer : *layers_) x = layer->as<HistoryLayerImpl>()->forward(x, words, pad);
  auto h = norm_->forward(x);
  BatchOutput out;
  out.word_pad = pad;
  out.action_logits = waypoint_space() ? score_batch(candidates_, h, tokens_all, b) : logits_->forward(h);
  out.progress = torch::sigmoid(progress_->forward(h).squeeze(-1));
  return out;
}

std::vector<int64_t> HistoryPolicy::state_sizes() const {
  std::vector<int64_t> s{words_.defined() ? words_.numel() : 0, valid_.defined() ? valid_.numel() : 0};
  for (const auto& c : cache_) s.push_back(c.defined() ? c.numel() : 0);
  return s;
}

}  // namespace rvinav::model
