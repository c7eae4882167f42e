#include "model/module_io.h"

#include <map>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace rvinav::model {

void load_module_checked(torch::nn::Module& m, torch::serialize::InputArchive& a, const std::string& path,
                         const std::string& key) {
  std::map<std::string, std::vector<int64_t>> want;
  for (const auto& p : m.named_parameters()) want[p.key()] = p.value().sizes().vec();
  for (const auto& p : m.named_buffers()) want[p.key()] = p.value().sizes().vec();
  try {
    m.load(a);
  } catch (const c10::Error& e) {
    std::string why = e.what_without_backtrace();
    fail(path, key, "", "weights do not match the stored options: " + why.substr(0, why.find('\n')));
  }
  for (const auto& p : m.named_parameters())
    if (p.value().sizes().vec() != want[p.key()]) fail(path, key, p.key(), "shape differs from the stored options");
}

std::string tensor_hash(const torch::Tensor& t) {
  auto c = t.detach().to(torch::kCPU).contiguous();
  uint64_t h = hash_string(torch::str(c.sizes()));
  h = hash_combine(h, hash_string(std::string_view(static_cast<const char*>(c.data_ptr()), c.nbytes())));
  return hash_hex(h);
}

Json tensor_hashes(const torch::nn::Module& m) {
  Json j = Json::object();
  for (const auto& [name, t] : m.named_parameters().pairs()) j[name] = tensor_hash(t);
  for (const auto& [name, t] : m.named_buffers().pairs()) j[name] = tensor_hash(t);
  return j;
}

void verify_tensor_hashes(const torch::nn::Module& m, const Json& want, const std::string& path, const std::string& key) {
  if (want.is_null()) return;
  const Json have = tensor_hashes(m);
  for (auto it = have.begin(); it != have.end(); ++it)
    if (!want.contains(it.key()) || want.at(it.key()) != it.value())
      fail(path, key, it.key(), "tensor data does not match the checksum stored with it: the file is corrupt");
}

}  // namespace rvinav::model
