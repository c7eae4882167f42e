#pragma once
// Weights files shared by the frozen encoders and the candidate waypoint predictor: loading a module from
// an archive with its shapes checked (Module::load silently adopts a stored tensor of another shape) and
// a checksum per tensor, so that a flipped bit is an Error naming the file and the tensor, not a model that
// quietly computes something else.
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

#include "core/config.h"

namespace rvinav::model {

// Every parameter's and buffer's shape, by name: what a module expects before it loads an archive.
std::map<std::string, std::vector<int64_t>> tensor_shapes(const torch::nn::Module& m);
// True when every element of `t` lies inside its storage (non-negative offset and strides). LibTorch's
// unpickler sets a tensor's sizes, strides and offset from the archive without checking them against its
// storage (whose size core/zip_integrity.h holds against the record), so a crafted file could make every
// read of a weight — its checksum, any forward — run past its data.
bool lies_within_storage(const torch::Tensor& t);
// After Module::load: Error naming `path`, `key` and the tensor when a parameter or buffer of `m` has
// another shape than `want` (Module::load silently adopts a stored tensor of another shape) or does not
// lie within its storage.
void check_loaded_tensors(const torch::nn::Module& m, const std::map<std::string, std::vector<int64_t>>& want,
                          const std::string& path, const std::string& key);

// Loads `m` from `a`; Error naming `path`, `key` (the archive entry) and the tensor when names or shapes
// differ or a tensor does not lie within its storage (check_loaded_tensors).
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
