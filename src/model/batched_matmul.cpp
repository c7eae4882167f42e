#include "model/batched_matmul.h"

#include <ATen/Parallel.h>
#include <cblas.h>

#include <vector>

namespace rvinav::model {
namespace {

// One operand as BLAS sees it: row-major with a leading dimension, or its transpose.
struct MatrixView {
  torch::Tensor t;  // keeps the storage alive (possibly a contiguous copy)
  CBLAS_TRANSPOSE trans = CblasNoTrans;
  int ld = 0;
};

MatrixView as_blas(const torch::Tensor& x) {
  const int64_t r = x.size(-2), c = x.size(-1), sr = x.stride(-2), sc = x.stride(-1);
  if (sc == 1 && sr >= std::max<int64_t>(1, c)) return {x, CblasNoTrans, static_cast<int>(sr)};
  if (sr == 1 && sc >= std::max<int64_t>(1, r)) return {x, CblasTrans, static_cast<int>(sc)};
  auto y = x.contiguous();
  return {y, CblasNoTrans, static_cast<int>(std::max<int64_t>(1, c))};
}

// Element offset of matrix g (row-major index over the leading dims) in x.
int64_t batch_offset(const torch::Tensor& x, int64_t g) {
  int64_t off = 0;
  for (int64_t d = x.dim() - 3; d >= 0; --d) {
    const int64_t n = x.size(d);
    off += (g % n) * x.stride(d);
    g /= n;
  }
  return off;
}

// out = a · b without autograd; a [..., M, K], b [..., K, N] on the CPU in float32.
torch::Tensor gemm_batched(const torch::Tensor& a_in, const torch::Tensor& b_in) {
  const int64_t M = a_in.size(-2), K = a_in.size(-1), N = b_in.size(-1);
  std::vector<int64_t> shape(a_in.sizes().begin(), a_in.sizes().end());
  shape.back() = N;
  auto out = torch::empty(shape, a_in.options());
  const int64_t G = out.numel() / std::max<int64_t>(1, M * N);
  if (out.numel() == 0) return out;
  if (K == 0) return out.zero_();
  auto a = as_blas(a_in), b = as_blas(b_in);
  const float* pa = a.t.data_ptr<float>();
  const float* pb = b.t.data_ptr<float>();
  float* pc = out.data_ptr<float>();
  std::vector<int64_t> oa(G), ob(G);
  for (int64_t g = 0; g < G; ++g) {
    oa[g] = batch_offset(a.t, g);
    ob[g] = batch_offset(b.t, g);
  }
  // Enough matrices per task (~256k multiply-adds) that a task outweighs the thread hand-off, which
  // costs most when another process holds the other core and the team waits for its second thread.
  const int64_t grain = std::max<int64_t>(1, (int64_t{1} << 18) / std::max<int64_t>(1, M * N * K));
  at::parallel_for(0, G, grain, [&](int64_t begin, int64_t end) {
    for (int64_t g = begin; g < end; ++g)
      cblas_sgemm(CblasRowMajor, a.trans, b.trans, static_cast<int>(M), static_cast<int>(N), static_cast<int>(K),
                  1.0f, pa + oa[g], a.ld, pb + ob[g], b.ld, 0.0f, pc + g * M * N, static_cast<int>(N));
  });
  return out;
}

struct BatchedMatmulFn : torch::autograd::Function<BatchedMatmulFn> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& a,
                               const torch::Tensor& b) {
    ctx->save_for_backward({a, b});
    return gemm_batched(a, b);
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    auto saved = ctx->get_saved_variables();
    const auto &a = saved[0], &b = saved[1], &g = grads[0];
    torch::Tensor ga, gb;
    if (ctx->needs_input_grad(0)) ga = gemm_batched(g, b.transpose(-2, -1));
    if (ctx->needs_input_grad(1)) gb = gemm_batched(a.transpose(-2, -1), g);
    return {ga, gb};
  }
};

}  // namespace

torch::Tensor batched_matmul(const torch::Tensor& a, const torch::Tensor& b) {
  const bool direct = a.device().is_cpu() && b.device().is_cpu() && a.scalar_type() == torch::kFloat32 &&
                      b.scalar_type() == torch::kFloat32 && a.dim() >= 3 && a.dim() == b.dim() &&
                      a.sizes().slice(0, a.dim() - 2) == b.sizes().slice(0, b.dim() - 2) &&
                      a.size(-1) == b.size(-2);
  if (!direct) return torch::matmul(a, b);
  return BatchedMatmulFn::apply(a, b);
}

}  // namespace rvinav::model
