#pragma once
// Batched matrix product for attention: LibTorch 1.13's CPU bmm (without MKL, as Debian builds it) loops
// over the batch through the dispatcher (three select() calls and an addmm per matrix), which for the
// fusion's 1,600 tiny per-head products per call cost more than the arithmetic. This calls BLAS sgemm
// per matrix directly on strided views (no copies for transposed operands), spread over the intra-op
// threads, with its own backward.
#include <torch/torch.h>

namespace rvinav::model {

// a [..., M, K], b [..., K, N] with the same leading dims → [..., M, N]. Float32 CPU tensors take the
// direct path (any strides with a unit stride in one of the last two dims); anything else goes to
// torch::matmul. Differentiable.
torch::Tensor batched_matmul(const torch::Tensor& a, const torch::Tensor& b);

}  // namespace rvinav::model
