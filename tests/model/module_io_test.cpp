// The checks a loaded module's tensors pass (model/module_io.h): LibTorch's unpickler takes an archive's
// sizes, strides and offset as they are, so a tensor can claim more elements than its storage holds.
#include "model/module_io.h"

#include <gtest/gtest.h>

#include "core/error.h"

using namespace rvinav;
using namespace rvinav::model;

namespace {

// A tensor over `storage` with the given geometry, set without LibTorch's checks, as the unpickler does.
torch::Tensor view_of(const torch::Tensor& storage, int64_t offset, std::vector<int64_t> sizes, std::vector<int64_t> strides) {
  torch::Tensor t = torch::empty({0});
  t.unsafeGetTensorImpl()->set_storage_keep_dtype(storage.storage());
  t.unsafeGetTensorImpl()->set_storage_offset(offset);
  t.unsafeGetTensorImpl()->set_sizes_and_strides(sizes, strides);
  return t;
}

}  // namespace

TEST(ModuleIo, TensorsThatReachPastTheirStorageAreFound) {
  const torch::Tensor s = torch::zeros({12});  // 48 bytes
  EXPECT_TRUE(lies_within_storage(s));
  EXPECT_TRUE(lies_within_storage(view_of(s, 0, {3, 4}, {4, 1})));
  EXPECT_TRUE(lies_within_storage(view_of(s, 2, {2, 5}, {5, 1})));   // elements 2..11
  EXPECT_TRUE(lies_within_storage(view_of(s, 0, {4, 3}, {1, 4})));   // transposed
  EXPECT_TRUE(lies_within_storage(view_of(s, 0, {100}, {0})));       // broadcast (stride 0)
  EXPECT_TRUE(lies_within_storage(view_of(s, 50, {0, 7}, {7, 1})));  // empty: reads nothing
  EXPECT_FALSE(lies_within_storage(view_of(s, 3, {2, 5}, {5, 1})));  // element 12
  EXPECT_FALSE(lies_within_storage(view_of(s, 0, {13}, {1})));
  EXPECT_FALSE(lies_within_storage(view_of(s, 12, {1}, {1})));
  // (A negative stride cannot be set this way: TensorImpl replaces it by the contiguous one.)
  EXPECT_FALSE(lies_within_storage(view_of(s, 0, {2, 2}, {int64_t{1} << 62, 1})));  // the product would overflow
  EXPECT_FALSE(lies_within_storage(view_of(s, -1, {1}, {1})));
}

TEST(ModuleIo, ALoadedTensorOfAnotherShapeOrPastItsStorageNamesTheFileAndTheTensor) {
  torch::nn::Linear m(3, 2);
  const auto want = tensor_shapes(*m);
  EXPECT_NO_THROW(check_loaded_tensors(*m, want, "w.pt", "rgb"));
  torch::Tensor w = m->weight;  // [2, 3]
  {
    torch::NoGradGuard g;
    w.unsafeGetTensorImpl()->set_sizes_and_strides(c10::IntArrayRef{2, 30}, c10::IntArrayRef{30, 1});
  }
  try {
    check_loaded_tensors(*m, want, "w.pt", "rgb");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "w.pt: rgb: weight: shape differs from the stored options");
  }
  auto want_big = want;
  want_big["weight"] = {2, 30};
  try {
    check_loaded_tensors(*m, want_big, "w.pt", "rgb");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "w.pt: rgb: weight: sizes, strides or offset reach past the tensor's stored data: the file is corrupt");
  }
}
