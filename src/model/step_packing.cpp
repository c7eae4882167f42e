#include "model/step_packing.h"

#include "core/error.h"

namespace rvinav::model {

StepPacking pack_steps(const torch::Tensor& step_mask) {
  StepPacking p;
  p.batch = step_mask.size(0);
  p.steps = step_mask.size(1);
  auto mask = step_mask.to(torch::kCPU, torch::kBool).contiguous();
  auto lengths = mask.sum(1);  // [B] int64
  auto t = torch::arange(p.steps).view({1, p.steps});
  if (!torch::equal(mask, t < lengths.view({p.batch, 1})))
    fail("batch", "", "step_mask", "real steps must start at step 0 without gaps (left-aligned trajectories)");
  p.order = std::get<1>(lengths.sort(/*stable=*/true, /*dim=*/0, /*descending=*/true));
  auto sorted = lengths.index_select(0, p.order);
  const int64_t* len = sorted.data_ptr<int64_t>();
  const int64_t* ord = p.order.data_ptr<int64_t>();
  std::vector<int64_t> flat, row;
  p.running.assign(static_cast<size_t>(p.steps), 0);
  for (int64_t s = 0; s < p.steps; ++s) {
    int64_t n = 0;
    while (n < p.batch && len[n] > s) ++n;
    p.running[static_cast<size_t>(s)] = n;
    for (int64_t r = 0; r < n; ++r) {
      flat.push_back(ord[r] * p.steps + s);
      row.push_back(ord[r]);
    }
  }
  // Packed position of step s of the trajectory at rank r: the rows of the steps before s, plus r.
  std::vector<int64_t> offset(static_cast<size_t>(p.steps) + 1, 0), rank(static_cast<size_t>(p.batch));
  for (size_t s = 0; s < p.running.size(); ++s) offset[s + 1] = offset[s] + p.running[s];
  for (int64_t r = 0; r < p.batch; ++r) rank[static_cast<size_t>(ord[r])] = r;
  const int64_t* len_b = lengths.data_ptr<int64_t>();
  std::vector<int64_t> by, from(flat.size());
  for (int64_t b = 0; b < p.batch; ++b) {
    p.lengths.push_back(len_b[b]);
    for (int64_t s = 0; s < len_b[b]; ++s) {
      const int64_t at = offset[static_cast<size_t>(s)] + rank[static_cast<size_t>(b)];
      from[static_cast<size_t>(at)] = static_cast<int64_t>(by.size());
      by.push_back(at);
    }
  }
  auto opts = torch::TensorOptions().dtype(torch::kLong);
  p.by_trajectory = torch::tensor(by, opts).to(step_mask.device());
  p.from_trajectory = torch::tensor(from, opts).to(step_mask.device());
  p.flat = torch::tensor(flat, opts).to(step_mask.device());
  p.row = torch::tensor(row, opts).to(step_mask.device());
  p.order = p.order.to(step_mask.device());
  return p;
}

torch::Tensor unpack_steps(const torch::Tensor& packed, const StepPacking& p) {
  auto sizes = packed.sizes().vec();
  sizes[0] = p.batch * p.steps;
  auto full = torch::zeros(sizes, packed.options()).index_copy(0, p.flat, packed);
  sizes.erase(sizes.begin());
  sizes.insert(sizes.begin(), {p.batch, p.steps});
  return full.view(sizes);
}

}  // namespace rvinav::model
