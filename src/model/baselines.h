#pragma once
// Baselines in the same framework, on the same 12-view features and behind the same Policy interface
// (DESIGN §6.13): Seq2Seq (GRU, VLN-CE), CMA (VLN-CE's cross-modal attention policy with progress
// monitor) and a full-history transformer (HAMT-like: each step attends over every past observation, so
// its per-step cost and held state grow with t). The unimodal controls are the `modality` switch of
// PolicyOptions and apply to every policy. In the waypoint space each scores the candidate tokens with
// its state vector (CandidateScorer: for CMA this is Hong et al.'s CWP-CMA). Their losses: L_Action and L_Pro (progress monitor); the
// RVI/ALG terms need heads these models do not have and are absent.
#include <torch/torch.h>

#include "model/candidate_scorer.h"
#include "model/instruction_encoder.h"
#include "model/layers.h"
#include "model/observation_encoder.h"
#include "model/policy.h"

namespace rvinav::model {

class Seq2SeqPolicy : public Policy {
 public:
  explicit Seq2SeqPolicy(const PolicyOptions& options);
  void reset(const torch::Tensor& instruction) override;
  StepOutput act(const StepObservation& obs) override;
  BatchOutput forward_batch(const TrajectoryBatch& batch) override;
  std::vector<int64_t> state_sizes() const override;

  ObservationEncoder obs_enc_{nullptr};
  torch::nn::Embedding embed_{nullptr};
  torch::nn::GRU text_{nullptr};
  torch::nn::GRUCell cell_{nullptr};
  torch::nn::Linear logits_{nullptr}, progress_{nullptr};  // logits_: low-level space only
  CandidateScorer candidates_{nullptr};                   // waypoint space only

 private:
  torch::Tensor encode(const torch::Tensor& tokens, const torch::Tensor& pad);  // → [B, d]
  torch::Tensor instr_, h_;
};

class CmaPolicy : public Policy {
 public:
  explicit CmaPolicy(const PolicyOptions& options);
  void reset(const torch::Tensor& instruction) override;
  StepOutput act(const StepObservation& obs) override;
  BatchOutput forward_batch(const TrajectoryBatch& batch) override;
  std::vector<int64_t> state_sizes() const override;

  ObservationEncoder obs_enc_{nullptr};
  torch::nn::Embedding embed_{nullptr};
  torch::nn::GRU text_{nullptr};  // bidirectional, d/2 per direction
  torch::nn::GRUCell state_cell_{nullptr}, second_cell_{nullptr};
  Attention text_attn_{nullptr}, visual_attn_{nullptr};
  torch::nn::Linear logits_{nullptr}, progress_{nullptr};  // logits_: low-level space only
  CandidateScorer candidates_{nullptr};                   // waypoint space only

 private:
  // One step: obs tokens [B, K+1, d] → {logits [B, A], progress [B]}, updating h1/h2. Waypoint space:
  // view_heading [B, K], candidates [B, C, 2], mask [B, C].
  std::pair<torch::Tensor, torch::Tensor> step(const torch::Tensor& obs, const torch::Tensor& words,
                                               const torch::Tensor& pad, torch::Tensor& h1, torch::Tensor& h2,
                                               const torch::Tensor& view_heading = {},
                                               const torch::Tensor& candidates = {}, const torch::Tensor& mask = {});
  torch::Tensor words_, pad_, h1_, h2_;
};

// Causal self-attention over the history + cross-attention to the words + FFN.
struct HistoryLayerImpl : torch::nn::Module {
  HistoryLayerImpl(int64_t d, int64_t heads, int64_t ffn, double dropout);
  // All positions with a causal mask: x [B, T, d] → [B, T, d].
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& words, const torch::Tensor& pad);
  // Only the last position: history [B, t+1, d] (this layer's inputs so far) → [B, 1, d]; hidden [B, 1, t+1]
  // (true = an entry of a row that did not act then).
  torch::Tensor forward_last(const torch::Tensor& history, const torch::Tensor& words, const torch::Tensor& pad,
                             const torch::Tensor& hidden = {});
  torch::nn::LayerNorm ln1_{nullptr}, ln2_{nullptr};
  Attention self_{nullptr};
  Mlp ffn_{nullptr};
  CrossLayer cross_{nullptr};
  Dropout drop_{nullptr};
};
TORCH_MODULE(HistoryLayer);

class HistoryPolicy : public Policy {
 public:
  explicit HistoryPolicy(const PolicyOptions& options);
  void reset(const torch::Tensor& instruction) override;
  StepOutput act(const StepObservation& obs) override;
  BatchOutput forward_batch(const TrajectoryBatch& batch) override;
  std::vector<int64_t> state_sizes() const override;

  ObservationEncoder obs_enc_{nullptr};
  torch::nn::Linear token_{nullptr};  // pooled o^t → one history token
  InstructionEncoder text_{nullptr};
  torch::nn::ModuleList layers_;
  torch::nn::LayerNorm norm_{nullptr};
  torch::nn::Linear logits_{nullptr}, progress_{nullptr};  // logits_: low-level space only
  CandidateScorer candidates_{nullptr};                   // waypoint space only

 private:
  torch::Tensor words_, pad_;
  std::vector<torch::Tensor> cache_;  // per layer: its inputs at every past step [B, t, d]
  torch::Tensor valid_;               // [B, t] bool: the row acted at that step
};

}  // namespace rvinav::model
