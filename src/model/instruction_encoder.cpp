#include "model/instruction_encoder.h"

namespace rvinav::model {

InstructionEncoderImpl::InstructionEncoderImpl(const InstructionEncoderOptions& o) : options(o) {
  embed_ = register_module("embed", torch::nn::Embedding(torch::nn::EmbeddingOptions(o.vocab_size, o.d).padding_idx(0)));
  pos_ = register_parameter("pos", torch::randn({o.max_len, o.d}) * 0.02);
  layers_ = register_module("layers", torch::nn::ModuleList());
  for (int64_t i = 0; i < o.layers; ++i) layers_->push_back(TransformerLayer(o.d, o.heads, o.ffn, o.dropout));
  norm_ = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.d})));
}

torch::Tensor InstructionEncoderImpl::forward(const torch::Tensor& tokens, const torch::Tensor& pad) {
  const int64_t L = tokens.size(1);
  auto x = embed_->forward(tokens) + pos_.narrow(0, 0, L).unsqueeze(0);
  if (options.sinusoidal) {
    auto positions = torch::arange(L, tokens.options().dtype(torch::kLong));
    x = x + sinusoidal_embedding(positions, options.d).to(x.scalar_type()).unsqueeze(0);
  }
  auto block = key_block(pad);
  for (auto& layer : *layers_) x = layer->as<TransformerLayerImpl>()->forward(x, block);
  return norm_->forward(x);
}

}  // namespace rvinav::model
