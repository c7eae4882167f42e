#include "train/frozen_encoders.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "sim/scene_model.h"
#include "test_scenes.h"
#include "test_support.h"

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
