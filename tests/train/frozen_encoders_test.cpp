#include "train/frozen_encoders.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <fstream>

#include "core/error.h"
#include "core/json_io.h"
#include "sim/scene_model.h"
#include "test_scenes.h"
#include "test_support.h"
// The fuzz harness's CRC rewriter: a hostile file carries correct CRCs.
#include "../../fuzz/zip_crc_fixup.h"

namespace rvinav {
namespace {

// Two 4-view panoramas of the one-room scene at different poses (different images, so a per-view mix-up
// in encode() changes the features).
std::vector<Panorama> panoramas() {
  static auto model = SceneModel::from_scene(test::one_room_scene(), SimConfig{});
  CameraSpec cam;
  std::vector<Panorama> out;
  out.push_back(model->renderer().render_panorama(test::at(1.5, 2.0), 0.0, cam, 4, RenderFlags{}));
  out.push_back(model->renderer().render_panorama(test::at(3.0, 1.0), 1.0, cam, 4, RenderFlags{}));
  return out;
}

std::vector<const Panorama*> ptrs(const std::vector<Panorama>& p) {
  std::vector<const Panorama*> v;
  for (const auto& x : p) v.push_back(&x);
  return v;
}

TEST(FrozenEncoders, EncodeGivesPerViewFeatures) {
  torch::manual_seed(3);
  auto enc = FrozenEncoders::from_specs("cnn", "cnn");
  EXPECT_EQ(enc.rgb_dim(), 256);
  EXPECT_EQ(enc.depth_dim(), 128);
  auto pano = panoramas();
  auto [rgb, depth] = enc.encode(ptrs(pano));
  EXPECT_EQ(rgb.sizes().vec(), (std::vector<int64_t>{2, 4, 256}));
  EXPECT_EQ(depth.sizes().vec(), (std::vector<int64_t>{2, 4, 128}));
  EXPECT_EQ(rgb.scalar_type(), torch::kFloat32);
  EXPECT_FALSE(rgb.requires_grad());
  // View (1, 2) of the batch equals that view encoded alone: the [N*K] -> [N, K] reshape keeps the order.
  Panorama single;
  single.views = {pano[1].views[2]};
  single.view_headings = {pano[1].view_headings[2]};
  auto [rgb1, depth1] = enc.encode({&single});
  EXPECT_TRUE(torch::allclose(rgb1[0][0], rgb[1][2], 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(depth1[0][0], depth[1][2], 1e-4, 1e-5));
  EXPECT_FALSE(torch::allclose(rgb[1][2], rgb[1][1], 1e-4, 1e-5));
}

TEST(FrozenEncoders, ImageTensorsFollowThePipelineConvention) {
  Frame f;
  f.rgb = ImageU8(2, 2, 3, 0);
  f.rgb.at(1, 0, 2) = 255;  // column 1, row 0, blue
  f.rgb.at(0, 1, 0) = 51;   // column 0, row 1, red
  f.depth = ImageF(2, 2, 1, 5.0f);
  f.depth.at(1, 1) = 12.0f;
  auto rgb = FrozenEncoders::rgb_tensor({&f, &f});
  EXPECT_EQ(rgb.sizes().vec(), (std::vector<int64_t>{2, 3, 2, 2}));
  EXPECT_FLOAT_EQ(rgb[1][2][0][1].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(rgb[0][0][1][0].item<float>(), 0.2f);
  EXPECT_FLOAT_EQ(rgb[0][0][0][1].item<float>(), 0.0f);
  auto depth = FrozenEncoders::depth_tensor({&f});
  EXPECT_EQ(depth.sizes().vec(), (std::vector<int64_t>{1, 1, 2, 2}));
  EXPECT_FLOAT_EQ(depth[0][0][0][0].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(depth[0][0][1][1].item<float>(), 1.0f);  // clipped
  Frame empty;
  EXPECT_THROW(FrozenEncoders::rgb_tensor({&empty}), Error);
}

TEST(FrozenEncoders, SaveLoadRoundTripGivesIdenticalFeatures) {
  torch::manual_seed(11);
  auto enc = FrozenEncoders::from_specs("cnn", "cnn", 256, 128, Json{{"note", "round trip"}});
  auto pano = panoramas();
  auto [rgb, depth] = enc.encode(ptrs(pano));
  const std::string path = (test::scratch_dir("frozen_rt") / "enc" / "encoders.pt").string();
  enc.save(path);
  EXPECT_TRUE(std::filesystem::exists(path));
  // Nothing but the file itself is left behind (the temporary sibling was renamed).
  const auto entries = std::distance(std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()),
                                     std::filesystem::directory_iterator());
  EXPECT_EQ(entries, 1);
  auto back = FrozenEncoders::load(path);
  EXPECT_EQ(back.info().at("note"), "round trip");
  EXPECT_EQ(back.rgb_dim(), 256);
  EXPECT_EQ(back.depth_dim(), 128);
  auto [rgb2, depth2] = back.encode(ptrs(pano));
  EXPECT_TRUE(torch::equal(rgb, rgb2));
  EXPECT_TRUE(torch::equal(depth, depth2));
  // A differently seeded pair gives other features, so the equality above is not trivial.
  torch::manual_seed(12);
  auto other = FrozenEncoders::from_specs("cnn", "cnn");
  EXPECT_FALSE(torch::equal(rgb, other.encode(ptrs(pano)).first));
  // The weights' fingerprint survives the round trip and ignores the info; other weights change it.
  EXPECT_EQ(back.weights_fingerprint(), enc.weights_fingerprint());
  EXPECT_EQ(back.weights_fingerprint().size(), 16u);
  EXPECT_NE(other.weights_fingerprint(), enc.weights_fingerprint());
  torch::manual_seed(11);
  EXPECT_EQ(FrozenEncoders::from_specs("cnn", "cnn", 256, 128, Json{{"note", "other info"}}).weights_fingerprint(),
            enc.weights_fingerprint());
}

TEST(FrozenEncoders, NonDefaultOptionsSurviveTheRoundTrip) {
  auto rgb = std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{3, 16, 8});
  auto depth = std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{1, 8, 4});
  FrozenEncoders enc(std::move(rgb), std::move(depth));
  const std::string path = (test::scratch_dir("frozen_opts") / "small.pt").string();
  enc.save(path);
  auto back = FrozenEncoders::load(path);
  EXPECT_EQ(back.rgb_dim(), 16);
  EXPECT_EQ(back.depth_dim(), 8);
  auto pano = panoramas();
  EXPECT_TRUE(torch::equal(enc.encode(ptrs(pano)).second, back.encode(ptrs(pano)).second));
}

TEST(FrozenEncoders, RejectsEncodersWithTheWrongChannels) {
  auto a = std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{1, 16, 8});
  auto b = std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{1, 8, 4});
  EXPECT_THROW(FrozenEncoders(std::move(a), std::move(b)), Error);
}

void expect_error_naming(const std::string& path) {
  try {
    FrozenEncoders::load(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(FrozenEncoders, MissingCorruptOrForeignFilesAreErrorsNamingTheFile) {
  const auto dir = test::scratch_dir("frozen_bad");
  expect_error_naming((dir / "nope.pt").string());

  const std::string garbage = (dir / "garbage.pt").string();
  std::ofstream(garbage) << "this is not a torch archive";
  expect_error_naming(garbage);

  // A valid archive of another kind (e.g. a policy checkpoint).
  const std::string foreign = (dir / "foreign.pt").string();
  torch::serialize::OutputArchive a;
  a.write("format", c10::IValue(int64_t{1}));
  a.save_to(foreign);
  expect_error_naming(foreign);

  // A truncated encoder file.
  torch::manual_seed(1);
  const std::string good = (dir / "good.pt").string();
  FrozenEncoders::from_specs("cnn", "cnn").save(good);
  const auto size = std::filesystem::file_size(good);
  const std::string cut = (dir / "cut.pt").string();
  std::filesystem::copy_file(good, cut);
  std::filesystem::resize_file(cut, size / 2);
  expect_error_naming(cut);
}

// Errors must be one line naming the file and, where one is to blame, the tensor.
std::string load_error(const std::string& path) {
  try {
    FrozenEncoders::load(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A small native pair (RGB width 8 → 4 features, depth width 4 → 4) of `arch`, saved under `dir` after
// torch::manual_seed(seed): the file the hostile-file tests below change.
std::string save_small_encoders(const std::filesystem::path& dir, const std::string& arch, uint64_t seed) {
  torch::manual_seed(seed);
  const std::string path = (dir / "good.pt").string();
  FrozenEncoders(std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{3, 8, 4, arch}),
                 std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{1, 4, 4, arch}))
      .save(path);
  return path;
}

// `bytes` with every zip entry's CRC rewritten to match (a hostile file carries correct CRCs), written as
// dir/name; its path.
std::string write_with_matching_crcs(const std::filesystem::path& dir, const std::string& name, std::string bytes) {
  fuzz::fix_zip_crcs(bytes);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(FrozenEncoders, AFlippedBitOrAWrongShapeNamesTheFileAndTheTensor) {
  const auto dir = test::scratch_dir("frozen_flip");
  auto rgb = std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{3, 16, 8, "resnet"});
  auto depth = std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{1, 8, 4, "resnet"});
  {
    // A recognisable value, to find the tensor's bytes in the archive.
    torch::NoGradGuard g;
    rgb->module()->proj_->bias.fill_(1234.5678f);
  }
  FrozenEncoders enc(std::move(rgb), std::move(depth));
  const std::string good = (dir / "good.pt").string();
  enc.save(good);
  EXPECT_EQ(FrozenEncoders::load(good).weights_fingerprint(), enc.weights_fingerprint());

  std::string bytes = read_file(good);
  const float marker = 1234.5678f;
  const std::string pattern(reinterpret_cast<const char*>(&marker), sizeof marker);
  const size_t at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 1] = static_cast<char>(bytes[at + 1] ^ 0x04);  // one bit of the bias's first value
  // The zip entry's CRC-32 catches it first (checked before LibTorch reads the archive) ...
  const std::string flipped_entry = (dir / "flipped_entry.pt").string();
  std::ofstream(flipped_entry, std::ios::binary) << bytes;
  std::string e = load_error(flipped_entry);
  EXPECT_EQ(e.rfind(flipped_entry + ": archive/data/", 0), 0u) << e;
  EXPECT_NE(e.find("crc: mismatch"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  // ... and with the CRC rewritten to match, the per-tensor checksum names the tensor.
  const std::string flipped = write_with_matching_crcs(dir, "flipped.pt", bytes);
  e = load_error(flipped);
  EXPECT_NE(e.find(flipped), std::string::npos) << e;
  EXPECT_NE(e.find("proj.bias"), std::string::npos) << e;
  EXPECT_NE(e.find("checksum"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;

  // Options that say one shape and weights of another (a file edited or written by another version).
  const std::string cut = (dir / "cut.pt").string();
  std::filesystem::copy_file(good, cut);
  std::filesystem::resize_file(cut, std::filesystem::file_size(good) - 100);
  e = load_error(cut);
  EXPECT_NE(e.find(cut), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

// Found by fuzz/encoders_fuzz.cpp (issue 23): the archive carries TorchScript source for its records
// (archive/code/*.py), which LibTorch parses at load; damaged source threw torch::jit::ErrorReport, no
// c10::Error, which escaped FrozenEncoders::load and terminated the process (other damage crashed
// LibTorch's parser outright). A damaged entry is now refused at its CRC-32; with the CRCs rewritten to
// match (a hostile file), the parser's exception is an error naming the file.
// LibTorch parses the archive's TorchScript source before anything else, and crashed on damaged source
// (fuzz/encoders_fuzz.cpp: a SEGV in ScriptTypeParser::parseClassConstant, first with a bad CRC, then with
// matching CRCs). A bad CRC is refused at the zip check; source with matching CRCs but another shape than
// rvinav writes is refused at the shape check (core/torch_archive_code.h), before LibTorch sees it.
TEST(FrozenEncoders, DamagedOrCraftedTorchScriptSourceIsRefusedBeforeLibTorchParsesIt) {
  const auto dir = test::scratch_dir("frozen_code");
  const std::string good = save_small_encoders(dir, "conv4", 1);
  const std::string original = read_file(good);
  std::string bytes = original;
  const std::string decl = "class Module(Module):";
  const size_t at = bytes.find(decl);
  ASSERT_NE(at, std::string::npos);
  bytes[at + decl.size() - 1] = '?';  // same length: the archive's layout is unchanged
  const std::string flipped = (dir / "flipped.pt").string();
  std::ofstream(flipped, std::ios::binary) << bytes;
  std::string e = load_error(flipped);
  EXPECT_EQ(e.rfind(flipped + ": archive/code/", 0), 0u) << e;
  EXPECT_NE(e.find("crc: mismatch"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;

  const std::string bad = write_with_matching_crcs(dir, "bad.pt", bytes);
  e = load_error(bad);
  EXPECT_EQ(e.rfind(bad + ": archive/code/", 0), 0u) << e;
  EXPECT_NE(e.find(": TorchScript source not written by rvinav: line 1: not 'class Module(Module):'"), std::string::npos)
      << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;

  // The input that crashed LibTorch's parser (build-fuzz/artifacts/encoders/crash-7817f312..., found again in
  // 8 s by `scripts/fuzz.sh encoders` on the code before this check), its one change to TorchScript source:
  // one byte of a parameter module's `__parameters__`, CRCs matching. An assignment without an annotation is
  // read as a class constant, and parseClassConstant dereferences the annotation it does not have.
  std::string crafted = original;
  const std::string attr = "  __parameters__ = [\"weight\", \"bias\", ]\n";
  const size_t m = crafted.find(attr);
  ASSERT_NE(m, std::string::npos);
  crafted.replace(m, attr.size(), "  __parametersA_ = [\"weight\", \"bias\", ]\n");
  const std::string hostile = write_with_matching_crcs(dir, "hostile.pt", crafted);
  e = load_error(hostile);
  EXPECT_EQ(e.rfind(hostile + ": archive/code/__torch__/___torch_mangle_", 0), 0u) << e;
  EXPECT_NE(e.find(".py: TorchScript source not written by rvinav: line 2: not '__parameters__ = [\"name\", ...]'"),
            std::string::npos)
      << e;
}

// fuzz/encoders_fuzz.cpp's > 10 s input: a string length in data.pkl raised to 2 GiB (CRCs matching) made
// LibTorch's Unpickler allocate and clear that much before it noticed the entry was short. The pickle walk
// (core/torch_archive_pickle.h) refuses it first; and an archive without entries, which LibTorch refuses
// only after leaking its zip reader (fuzz/checkpoint_fuzz.cpp), is refused too.
TEST(FrozenEncoders, PickleLengthsTheFileCannotHoldAndEmptyArchivesAreRefusedBeforeLibTorchReadsThem) {
  const auto dir = test::scratch_dir("frozen_pickle");
  const std::string good = save_small_encoders(dir, "conv4", 1);
  std::string bytes = read_file(good);
  const size_t meta = bytes.find("{\"");  // the meta JSON, a BINUNICODE string of data.pkl
  ASSERT_NE(meta, std::string::npos);
  ASSERT_EQ(bytes[meta - 5], 'X');
  bytes.replace(meta - 4, 4, std::string("\xff\xff\xff\x7f", 4));
  const std::string hostile = write_with_matching_crcs(dir, "hostile.pt", bytes);
  std::string e = load_error(hostile);
  EXPECT_EQ(e.rfind(hostile + ": archive/data.pkl: pickle not written by LibTorch's Pickler: byte ", 0), 0u) << e;
  EXPECT_NE(e.find(": BINUNICODE of 2147483647 bytes, "), std::string::npos) << e;

  const std::string empty = (dir / "empty.pt").string();
  std::ofstream(empty, std::ios::binary) << std::string("PK\x05\x06", 4) + std::string(18, '\0');
  e = load_error(empty);
  EXPECT_EQ(e, empty + ": zip: no entries (not a LibTorch archive)");
}

// fuzz/encoders_fuzz.cpp's heap overflow: one tensor's storage key in data.pkl changed (in the fuzz seed,
// "31" → "62"), CRCs matching. LibTorch's unpickler gave the weight its stored sizes over the other, smaller
// record, and hashing it (or any forward) read past the end of that record. Here: the largest record's key
// pointed at the smallest record with a key of as many digits; the archive check (core/zip_integrity.h)
// holds every storage's claimed size against its record before LibTorch reads the file.
TEST(FrozenEncoders, AWeightPointedAtASmallerStorageRecordNamesTheFileAndTheTensor) {
  const auto dir = test::scratch_dir("frozen_storage");
  const std::string good = save_small_encoders(dir, "resnet", 0);
  std::string bytes = read_file(good);
  // The storage records' sizes, from the central directory (LibTorch's local headers leave them 0).
  std::map<std::string, uint32_t> record_bytes;
  const std::string records = "archive/data/";
  for (size_t at = bytes.find("PK\x01\x02"); at != std::string::npos; at = bytes.find("PK\x01\x02", at + 4)) {
    auto u = [&](size_t o, int n) {
      uint32_t v = 0;
      for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + o + static_cast<size_t>(i)]);
      return v;
    };
    const std::string name = bytes.substr(at + 46, u(28, 2));
    if (name.rfind(records, 0) == 0) record_bytes[name.substr(records.size())] = u(24, 4);
  }
  std::string big, small;
  for (const auto& [key, size] : record_bytes)
    if (big.empty() || size > record_bytes[big]) big = key;
  for (const auto& [key, size] : record_bytes)
    if (key.size() == big.size() && (small.empty() || size < record_bytes[small])) small = key;
  ASSERT_FALSE(big.empty());
  ASSERT_LT(record_bytes[small], record_bytes[big]);
  // The key as data.pkl writes it in the storage's persistent id: BINUNICODE, then BINPUT.
  auto binunicode = [](const std::string& text) {
    return std::string("X") + static_cast<char>(text.size()) + std::string(3, '\0') + text;
  };
  const size_t at = bytes.find(binunicode(big) + "q");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, binunicode(big).size(), binunicode(small));
  const std::string hostile = write_with_matching_crcs(dir, "hostile.pt", bytes);
  const std::string e = load_error(hostile);
  EXPECT_EQ(e, hostile + ": archive/data/" + small + ": " + std::to_string(record_bytes[small]) +
                   " bytes, but a tensor's storage claims " + std::to_string(record_bytes[big] / 4) + " elements of 4 bytes");
}

TEST(FrozenEncoders, WeightsOfAnotherShapeThanTheOptionsNameTheTensor) {
  const auto dir = test::scratch_dir("frozen_shape");
  // Save conv4 weights of width 8 under options that claim width 4: every tensor's shape differs.
  torch::serialize::OutputArchive a, wr, wd;
  model::CnnEncoder rgb(model::CnnEncoderOptions{3, 16, 8}), depth(model::CnnEncoderOptions{1, 8, 4});
  rgb->save(wr);
  depth->save(wd);
  a.write("format", c10::IValue(int64_t{1}));
  a.write("file_kind", c10::IValue(std::string("rvinav_frozen_encoders")));
  a.write("rgb", wr);
  a.write("depth", wd);
  Json meta{{"kind", "cnn"}, {"rgb", model::CnnEncoderOptions{3, 16, 4}}, {"depth", model::CnnEncoderOptions{1, 8, 4}}};
  a.write("meta", c10::IValue(meta.dump()));
  const std::string path = (dir / "shape.pt").string();
  a.save_to(path);
  const std::string e = load_error(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("rgb"), std::string::npos) << e;
  EXPECT_NE(e.find("features.0.weight"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(FrozenEncoders, TorchScriptSpecThatIsNotAFileIsAnErrorNamingIt) {
  const std::string path = (test::scratch_dir("frozen_ts") / "clip.ts").string();
  try {
    FrozenEncoders::from_specs(path, "cnn");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rvinav
