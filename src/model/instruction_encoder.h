#pragma once
// Instruction encoder (DESIGN §6.7): token embedding + position + a text transformer, run once per episode.
// The learned position table starts at std 0.02 against embeddings of std 1 (v2: little survives of word
// order, two copies of a word come out nearly alike); `sinusoidal` adds the fixed sinusoidal code of the
// position on top, at the embeddings' scale, so word order is there from the first update.
#include <torch/torch.h>

#include "core/config.h"
#include "model/layers.h"

namespace rvinav::model {

struct InstructionEncoderOptions {
  int64_t d = 128;
  int64_t vocab_size = 2504;
  int64_t max_len = 160;  // L
  int64_t layers = 2;
  int64_t heads = 4;
  int64_t ffn = 256;
  double dropout = 0.1;
  bool sinusoidal = false;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(InstructionEncoderOptions, d, vocab_size, max_len, layers, heads,
                                                ffn, dropout, sinusoidal)

struct InstructionEncoderImpl : torch::nn::Module {
  explicit InstructionEncoderImpl(const InstructionEncoderOptions& o);
  // tokens [B, L] int64 (L ≤ max_len, ids < vocab_size), pad [B, L] bool (true = pad) → words [B, L, d]
  torch::Tensor forward(const torch::Tensor& tokens, const torch::Tensor& pad);
  InstructionEncoderOptions options;
  torch::nn::Embedding embed_{nullptr};
  torch::Tensor pos_;  // [max_len, d]
  torch::nn::ModuleList layers_;
  torch::nn::LayerNorm norm_{nullptr};
};
TORCH_MODULE(InstructionEncoder);

}  // namespace rvinav::model
