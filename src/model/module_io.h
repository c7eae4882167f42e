#pragma once
// Weights files shared by the frozen encoders and the candidate waypoint predictor: loading a module from
// an archive with its shapes checked (Module::load silently adopts a stored tensor of another shape) and
// a checksum per tensor, so that a flipped bit is an Error naming the file and the tensor, not a model that
// quietly computes something else.
#include <torch/torch.h>

#include <string>

#include "core/config.h"

namespace rvinav::model {

// Loads `m` from `a`; Error naming `path`, `key` (the archive entry) and the tensor when names or shapes differ.
void load_module_checked(torch::nn::Module& m, torch::serialize::InputArchive& a, const std::string& path,
                         const std::string& key);
// FNV-1a of a tensor's shape and bytes (16 hex digits).
std::string tensor_hash(const torch::Tensor& t);
// {name: tensor_hash} over the module's parameters and buffers.
Json tensor_hashes(const torch::nn::Module& m);
// Error naming `path`, `key` and the first tensor whose hash differs from `want` (a null `want`: files
// written before checksums were stored, accepted).
void verify_tensor_hashes(const torch::nn::Module& m, const Json& want, const std::string& path, const std::string& key);

}  // namespace rvinav::model
