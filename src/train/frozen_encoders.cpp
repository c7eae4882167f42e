#include "train/frozen_encoders.h"

#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/rng.h"
#include "core/zip_integrity.h"
#include "model/module_io.h"

namespace rvinav {
namespace {

constexpr int64_t kFormat = 1;
constexpr const char* kFileKind = "rvinav_frozen_encoders";

model::CnnImageEncoder* as_cnn(model::ImageEncoder* e) { return dynamic_cast<model::CnnImageEncoder*>(e); }

}  // namespace

FrozenEncoders::FrozenEncoders(std::unique_ptr<model::ImageEncoder> rgb, std::unique_ptr<model::ImageEncoder> depth,
                               Json info)
    : rgb_(std::move(rgb)), depth_(std::move(depth)), info_(std::move(info)) {
  if (!rgb_ || !depth_) throw Error("FrozenEncoders: both an RGB and a depth encoder are required");
  if (rgb_->in_channels() != 3)
    throw Error("FrozenEncoders: the RGB encoder takes " + std::to_string(rgb_->in_channels()) + " channels, not 3");
  if (depth_->in_channels() != 1)
    throw Error("FrozenEncoders: the depth encoder takes " + std::to_string(depth_->in_channels()) +
                " channels, not 1");
  if (!info_.is_object()) info_ = Json::object();
}

FrozenEncoders FrozenEncoders::from_specs(const std::string& rgb_spec, const std::string& depth_spec,
                                          int64_t rgb_dim, int64_t depth_dim, Json info) {
  auto rgb = model::make_image_encoder(rgb_spec, 3, rgb_dim);
  auto depth = model::make_image_encoder(depth_spec, 1, depth_dim);
  if (!info.is_object()) info = Json::object();
  if (rgb->kind() == "torchscript") info["rgb_path"] = rgb_spec;
  if (depth->kind() == "torchscript") info["depth_path"] = depth_spec;
  return FrozenEncoders(std::move(rgb), std::move(depth), std::move(info));
}

int64_t FrozenEncoders::rgb_dim() const { return rgb_->out_dim(); }
int64_t FrozenEncoders::depth_dim() const { return depth_->out_dim(); }

void FrozenEncoders::to(const std::string& device) {
  device_ = torch::Device(device);
  rgb_->to(device_);
  depth_->to(device_);
}

std::string FrozenEncoders::weights_fingerprint() const {
  uint64_t h = hash_string(kFileKind);
  auto* rgb = as_cnn(rgb_.get());
  auto* depth = as_cnn(depth_.get());
  if (rgb && depth) {
    auto mix = [&h](const std::string& name, const torch::Tensor& t) {
      auto c = t.detach().to(torch::kCPU).contiguous();
      h = hash_combine(h, hash_string(name + torch::str(c.sizes())));
      h = hash_combine(h, hash_string(std::string_view(static_cast<const char*>(c.data_ptr()), c.nbytes())));
    };
    for (auto* enc : {rgb, depth}) {
      for (const auto& [name, t] : enc->module()->named_parameters().pairs()) mix(name, t);
      for (const auto& [name, t] : enc->module()->named_buffers().pairs()) mix(name, t);
    }
  } else {
    for (const char* key : {"rgb_path", "depth_path"})
      h = hash_combine(h, hash_string(read_file(info_.value(key, std::string()))));
  }
  return hash_hex(h);
}

void FrozenEncoders::save(const std::string& path) const {
  Json meta{{"info", info_}};
  torch::serialize::OutputArchive a;
  a.write("format", c10::IValue(kFormat));
  a.write("file_kind", c10::IValue(std::string(kFileKind)));
  auto* rgb = as_cnn(rgb_.get());
  auto* depth = as_cnn(depth_.get());
  if (rgb && depth) {
    meta["kind"] = "cnn";
    meta["rgb"] = rgb->module()->options;
    meta["depth"] = depth->module()->options;
    torch::serialize::OutputArchive wr, wd;
    // Weights are always stored on the CPU so that a file written on a GPU loads anywhere.
    auto save_cpu = [](model::CnnEncoder& m, torch::serialize::OutputArchive& out, const torch::Device& dev) {
      m->to(torch::kCPU);
      m->save(out);
      m->to(dev);
    };
    save_cpu(rgb->module(), wr, device_);
    save_cpu(depth->module(), wd, device_);
    meta["checksums"] = Json{{"rgb", model::tensor_hashes(*rgb->module())}, {"depth", model::tensor_hashes(*depth->module())}};
    a.write("rgb", wr);
    a.write("depth", wd);
  } else {
    if (!info_.contains("rgb_path") || !info_.contains("depth_path") || rgb || depth)
      fail(path, "", "", "only a pair of native CNN encoders, or a TorchScript pair built with from_specs(), can be saved");
    meta["kind"] = "torchscript";
    meta["rgb_dim"] = rgb_dim();
    meta["depth_dim"] = depth_dim();
  }
  a.write("meta", c10::IValue(meta.dump()));
  // Serialised in memory and written by rvinav's own atomic writer: LibTorch's file writer throws from its
  // destructor when a write fails (a full disk, `ulimit -f`), which terminates the process.
  std::ostringstream bytes;
  a.save_to(bytes);
  write_file_atomic(path, bytes.str());
}

FrozenEncoders FrozenEncoders::load(const std::string& path, const std::string& device) {
  if (!std::filesystem::exists(path)) fail(path, "", "", "no such encoder file");
  // LibTorch's reader ignores the zip entries' CRC-32 and trusts what it parses (TorchScript source,
  // pickles, storage sizes); crafted files crashed it (fuzz/encoders_fuzz.cpp). Check the archive first, as
  // checkpoints do, so that a damaged or crafted file is an error naming the entry.
  verify_torch_archive(path);
  torch::serialize::InputArchive a;
  try {
    a.load_from(path, torch::Device(torch::kCPU));
  } catch (const c10::Error& e) {
    // The archive's index sits at its end, so a truncated file cannot be opened at all.
    std::string why = e.what_without_backtrace();
    why = why.substr(0, why.find('\n'));
    fail(path, "", "", "not a readable encoder file (truncated or not a zip archive, " +
                           std::to_string(std::filesystem::file_size(path)) + " bytes): " + why);
  } catch (const std::exception& e) {
    // The archive holds TorchScript source (archive/code/*.py) that LibTorch parses; a damaged one throws
    // torch::jit::ErrorReport, which is no c10::Error (found by fuzz/encoders_fuzz.cpp). Its message quotes
    // the source over several lines: the first is the reason.
    std::string why = e.what();
    why = why.substr(0, why.find('\n'));
    fail(path, "", "", "not a readable encoder file (its TorchScript records do not parse): " + why);
  }
  c10::IValue v;
  if (!a.try_read("file_kind", v) || !v.isString() || v.toStringRef() != kFileKind)
    fail(path, "", "file_kind", "not an encoder file written by `rvinav train encoders`");
  if (!a.try_read("format", v) || !v.isInt()) fail(path, "encoders", "format", "missing");
  if (v.toInt() != kFormat) fail(path, "encoders", "format", "version " + std::to_string(v.toInt()) + " not supported");
  if (!a.try_read("meta", v) || !v.isString()) fail(path, "encoders", "meta", "missing or not a string");
  Json meta;
  try {
    meta = Json::parse(v.toStringRef());
  } catch (const nlohmann::json::exception& e) {
    fail(path, "encoders", "meta", std::string("bad JSON: ") + e.what());
  }
  const std::string kind = meta.value("kind", std::string());
  Json info = meta.value("info", Json::object());
  std::unique_ptr<FrozenEncoders> out;
  try {
    if (kind == "cnn") {
      auto ro = meta.at("rgb").get<model::CnnEncoderOptions>();
      auto dopt = meta.at("depth").get<model::CnnEncoderOptions>();
      auto rgb = std::make_unique<model::CnnImageEncoder>(ro);
      auto depth = std::make_unique<model::CnnImageEncoder>(dopt);
      for (auto [key, enc] : {std::pair<const char*, model::CnnImageEncoder*>{"rgb", rgb.get()}, {"depth", depth.get()}}) {
        torch::serialize::InputArchive w;
        if (!a.try_read(key, w)) fail(path, "encoders", key, "weights missing");
        model::load_module_checked(*enc->module(), w, path, key);
        model::verify_tensor_hashes(*enc->module(), meta.contains("checksums") ? meta["checksums"].value(key, Json()) : Json(), path,
                      key);
      }
      out = std::make_unique<FrozenEncoders>(std::move(rgb), std::move(depth), std::move(info));
    } else if (kind == "torchscript") {
      out = std::make_unique<FrozenEncoders>(from_specs(info.at("rgb_path").get<std::string>(),
                                                        info.at("depth_path").get<std::string>(),
                                                        meta.at("rgb_dim").get<int64_t>(),
                                                        meta.at("depth_dim").get<int64_t>(), info));
    } else {
      fail(path, "encoders", "kind", "unknown encoder kind '" + kind + "'");
    }
  } catch (const nlohmann::json::exception& e) {
    fail(path, "encoders", "meta", e.what());
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    fail(path, "encoders", "", what);
  }
  out->to(device);
  return std::move(*out);
}

torch::Tensor FrozenEncoders::rgb_tensor(const std::vector<const Frame*>& frames) {
  if (frames.empty()) throw Error("rgb_tensor: no frames");
  const int w = frames[0]->rgb.width, h = frames[0]->rgb.height;
  if (w == 0 || h == 0) throw Error("rgb_tensor: the frames have no RGB image (render them with rgb = true)");
  auto t = torch::empty({static_cast<int64_t>(frames.size()), h, w, 3}, torch::kUInt8);
  uint8_t* dst = t.data_ptr<uint8_t>();
  const size_t n = static_cast<size_t>(w) * h * 3;
  for (size_t i = 0; i < frames.size(); ++i) {
    const ImageU8& im = frames[i]->rgb;
    if (im.width != w || im.height != h || im.channels != 3)
      throw Error("rgb_tensor: frame " + std::to_string(i) + " is " + std::to_string(im.width) + "x" +
                  std::to_string(im.height) + "x" + std::to_string(im.channels) + ", expected " + std::to_string(w) +
                  "x" + std::to_string(h) + "x3");
    std::copy(im.data.begin(), im.data.end(), dst + i * n);
  }
  return t.permute({0, 3, 1, 2}).to(torch::kFloat32).div_(255.0).contiguous();
}

torch::Tensor FrozenEncoders::depth_tensor(const std::vector<const Frame*>& frames, double max_depth) {
  if (frames.empty()) throw Error("depth_tensor: no frames");
  if (!(max_depth > 0)) throw Error("depth_tensor: max_depth must be > 0");
  const int w = frames[0]->depth.width, h = frames[0]->depth.height;
  if (w == 0 || h == 0) throw Error("depth_tensor: the frames have no depth image (render them with depth = true)");
  auto t = torch::empty({static_cast<int64_t>(frames.size()), 1, h, w}, torch::kFloat32);
  float* dst = t.data_ptr<float>();
  const size_t n = static_cast<size_t>(w) * h;
  for (size_t i = 0; i < frames.size(); ++i) {
    const ImageF& im = frames[i]->depth;
    if (im.width != w || im.height != h || im.channels != 1)
      throw Error("depth_tensor: frame " + std::to_string(i) + " is " + std::to_string(im.width) + "x" +
                  std::to_string(im.height) + ", expected " + std::to_string(w) + "x" + std::to_string(h));
    std::copy(im.data.begin(), im.data.end(), dst + i * n);
  }
  return t.div_(max_depth).clamp_(0.0, 1.0);
}

namespace {

// The frames of N panoramas of K views each, panorama-major; Error when the panoramas differ in K.
std::vector<const Frame*> panorama_frames(const std::vector<const Panorama*>& panoramas, const char* who) {
  if (panoramas.empty()) throw Error(std::string(who) + ": no panoramas");
  const size_t K = panoramas[0]->views.size();
  if (K == 0) throw Error(std::string(who) + ": panorama 0 has no views");
  std::vector<const Frame*> frames;
  frames.reserve(panoramas.size() * K);
  for (size_t i = 0; i < panoramas.size(); ++i) {
    if (panoramas[i]->views.size() != K)
      throw Error(std::string(who) + ": panorama " + std::to_string(i) + " has " +
                  std::to_string(panoramas[i]->views.size()) + " views, panorama 0 has " + std::to_string(K));
    for (const Frame& f : panoramas[i]->views) frames.push_back(&f);
  }
  return frames;
}

}  // namespace

std::pair<torch::Tensor, torch::Tensor> FrozenEncoders::encode(const std::vector<const Panorama*>& panoramas) const {
  const std::vector<const Frame*> frames = panorama_frames(panoramas, "FrozenEncoders::encode");
  torch::NoGradGuard no_grad;
  const auto N = static_cast<int64_t>(panoramas.size());
  const auto k = static_cast<int64_t>(panoramas[0]->views.size());
  auto rgb = rgb_->encode(rgb_tensor(frames).to(device_)).to(torch::kCPU, torch::kFloat32);
  auto depth = depth_->encode(depth_tensor(frames).to(device_)).to(torch::kCPU, torch::kFloat32);
  return {rgb.reshape({N, k, rgb_dim()}), depth.reshape({N, k, depth_dim()})};
}

torch::Tensor FrozenEncoders::encode_depth(const std::vector<const Panorama*>& panoramas, torch::Tensor* images) const {
  const std::vector<const Frame*> frames = panorama_frames(panoramas, "FrozenEncoders::encode_depth");
  torch::NoGradGuard no_grad;
  const auto N = static_cast<int64_t>(panoramas.size());
  const auto k = static_cast<int64_t>(panoramas[0]->views.size());
  const torch::Tensor d = depth_tensor(frames);
  if (images) *images = d.reshape({N, k, 1, d.size(2), d.size(3)});
  return depth_->encode(d.to(device_)).to(torch::kCPU, torch::kFloat32).reshape({N, k, depth_dim()});
}

}  // namespace rvinav
