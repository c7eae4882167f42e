#include "model/module_io.h"

#include <map>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace rvinav::model {

std::map<std::string, std::vector<int64_t>> tensor_shapes(const torch::nn::Module& m) {
  std::map<std::string, std::vector<int64_t>> shapes;
  for (const auto& p : m.named_parameters()) shapes[p.key()] = p.value().sizes().vec();
  for (const auto& p : m.named_buffers()) shapes[p.key()] = p.value().sizes().vec();
  return shapes;
}

bool lies_within_storage(const torch::Tensor& t) {
  if (!t.defined() || t.numel() == 0) return true;
  if (!t.has_storage() || t.storage_offset() < 0) return false;
  const auto bytes = static_cast<int64_t>(t.storage().nbytes());
  const auto item = static_cast<int64_t>(t.element_size());
  // The last element's index, summed so that no product can overflow: a stride beyond the storage fails.
  int64_t last = t.storage_offset();
  for (int64_t d = 0; d < t.dim(); ++d) {
    if (t.size(d) <= 1 || t.stride(d) == 0) continue;  // stride 0: a broadcast dimension reads one element
    if (t.stride(d) < 0 || (t.size(d) - 1) > bytes / t.stride(d)) return false;
    last += (t.size(d) - 1) * t.stride(d);
    if (last > bytes) return false;
  }
  return (last + 1) * item <= bytes;
}

void check_loaded_tensors(const torch::nn::Module& m, const std::map<std::string, std::vector<int64_t>>& want,
                          const std::string& path, const std::string& key) {
  auto check = [&](const std::string& name, const torch::Tensor& t) {
    const auto it = want.find(name);
    if (it == want.end() || t.sizes().vec() != it->second) fail(path, key, name, "shape differs from the stored options");
    if (!lies_within_storage(t))
      fail(path, key, name, "sizes, strides or offset reach past the tensor's stored data: the file is corrupt");
  };
  for (const auto& p : m.named_parameters()) check(p.key(), p.value());
  for (const auto& p : m.named_buffers()) check(p.key(), p.value());
}

void load_module_checked(torch::nn::Module& m, torch::serialize::InputArchive& a, const std::string& path,
                         const std::string& key) {
  const auto want = tensor_shapes(m);
  try {
    m.load(a);
  } catch (const c10::Error& e) {
    std::string why = e.what_without_backtrace();
    fail(path, key, "", "weights do not match the stored options: " + why.substr(0, why.find('\n')));
  }
  check_loaded_tensors(m, want, path, key);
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
