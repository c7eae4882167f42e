#include "model/policy.h"

#include "core/error.h"
#include "model/baselines.h"
#include "model/isr_policy.h"
#include "model/torch_threads.h"

namespace rvinav::model {

torch::Device parse_device(const std::string& name) {
  if (name == "cpu") return torch::Device(torch::kCPU);
  if (name.rfind("cuda", 0) == 0) {
    if (!torch::cuda::is_available()) fail("", "model", "device", "'" + name + "' asked for but CUDA is not available");
    return torch::Device(name);
  }
  fail("", "model", "device", "'" + name + "' is not cpu|cuda|cuda:N");
}

Policy::Policy(PolicyOptions options)
    : options_(std::move(options)), action_space_(make_action_space(options_.action_space)) {
  validate(options_);
}

void Policy::set_device(const torch::Device& device) {
  device_ = device;
  to(device);
}

ObservationEncoderOptions Policy::observation_options() const {
  return {options_.d, options_.rgb_dim, options_.depth_dim, action_space_->num_actions(), waypoint_space()};
}

LossOptions Policy::effective_loss() const {
  LossOptions lo = options_.loss;
  if (waypoint_space()) lo.gamma_iw = 1.0;
  return lo;
}

LossResult Policy::loss(const TrajectoryBatch& batch, const BatchOutput& out) const {
  auto b = batch.to(device_);
  return compute_losses(effective_loss(), options_.k, b, out);
}

LossResult Policy::forward_loss(const TrajectoryBatch& batch) {
  auto b = batch.to(device_);
  if (!b.query_step.defined()) b.query_step = query_steps(b);
  auto out = forward_batch(b);
  return compute_losses(effective_loss(), options_.k, b, out);
}

std::pair<torch::Tensor, torch::Tensor> Policy::prepare_instruction(const torch::Tensor& tokens_in) const {
  if (!tokens_in.defined() || tokens_in.dim() != 2) fail("instruction", "", "tokens", "expected [B, L] token ids");
  auto tokens = tokens_in.to(device_, torch::kLong);
  const int64_t max_len = options_.max_instruction_len;
  if (tokens.size(1) > max_len) {
    // VLN-CE pads instructions to 200 tokens: padding past L is dropped, real words past L are an error.
    if ((tokens.narrow(1, max_len, tokens.size(1) - max_len) != 0).any().item<bool>())
      fail("instruction", "", "tokens", "longer than max_instruction_len = " + std::to_string(max_len));
    tokens = tokens.narrow(1, 0, max_len);
  }
  if (tokens.size(1) == 0) fail("instruction", "", "tokens", "empty");
  if ((tokens < 0).any().item<bool>() || (tokens >= options_.vocab_size).any().item<bool>())
    fail("instruction", "", "tokens", "id outside [0, vocab_size = " + std::to_string(options_.vocab_size) + ")");
  auto pad = tokens == 0;
  if (options_.modality == "vision_only") {
    // The instruction is replaced by padding: one visible <pad> token so attention has a key, and it
    // carries no information about the episode.
    tokens = torch::zeros_like(tokens);
    pad = torch::ones_like(pad);
    pad.select(1, 0).fill_(false);
  } else if (pad.all(1).any().item<bool>()) {
    fail("instruction", "", "tokens", "an instruction has no tokens (all padding)");
  }
  return {tokens, pad};
}

TrajectoryBatch Policy::prepare_batch(const TrajectoryBatch& batch) const {
  validate_batch(batch, options_.rgb_dim, options_.depth_dim, false);
  const char* prev = waypoint_space() ? "prev_move" : "prev_action";
  if (!previous(batch).defined()) fail("batch", "", prev, "missing (needed by the " + options_.action_space + " space)");
  if (waypoint_space() && (!batch.candidates.defined() || batch.candidates.size(2) != kMaxWaypointCandidates))
    fail("batch", "", "candidates", "expected [B, T, " + std::to_string(kMaxWaypointCandidates) + ", 2]");
  auto b = batch.to(device_);
  if (options_.modality == "language_only") {
    b.rgb = torch::zeros_like(b.rgb);
    b.depth = torch::zeros_like(b.depth);
    b.view_heading = torch::zeros_like(b.view_heading);
    b.pose = torch::zeros_like(b.pose);
    // The candidates come from the depth images: where they point is an observation too (their count,
    // the mask, is kept so that the choice stays among real candidates).
    if (b.candidates.defined()) b.candidates = torch::zeros_like(b.candidates);
  }
  return b;
}

StepObservation Policy::prepare_step(const StepObservation& obs) const {
  if (!obs.rgb.defined() || obs.rgb.dim() != 3 || obs.rgb.size(2) != options_.rgb_dim)
    fail("observation", "", "rgb", "expected [B, K, " + std::to_string(options_.rgb_dim) + "]");
  const int64_t B = obs.rgb.size(0), K = obs.rgb.size(1);
  if (B != batch_) fail("observation", "", "rgb", "batch " + std::to_string(B) + " but reset() had " + std::to_string(batch_));
  auto check = [&](const char* f, const torch::Tensor& t, std::vector<int64_t> s) {
    if (!t.defined() || t.sizes().vec() != s) fail("observation", "", f, "wrong shape");
  };
  check("depth", obs.depth, {B, K, options_.depth_dim});
  check("view_heading", obs.view_heading, {B, K});
  check("pose", obs.pose, {B, 4});
  if (waypoint_space()) {
    check("prev_move", obs.prev_move, {B, 4});
    check("candidates", obs.candidates, {B, kMaxWaypointCandidates, 2});
    check("candidate_mask", obs.candidate_mask, {B, kMaxWaypointCandidates});
  } else {
    check("prev_action", obs.prev_action, {B});
  }
  StepObservation o;
  o.decode_map = obs.decode_map;
  o.rgb = obs.rgb.to(device_, torch::kFloat32);
  o.depth = obs.depth.to(device_, torch::kFloat32);
  o.view_heading = obs.view_heading.to(device_, torch::kFloat32);
  o.pose = obs.pose.to(device_, torch::kFloat32);
  if (waypoint_space()) {
    o.prev_move = obs.prev_move.to(device_, torch::kFloat32);
    o.candidates = obs.candidates.to(device_, torch::kFloat32);
    o.candidate_mask = obs.candidate_mask.to(device_, torch::kBool);
  } else {
    o.prev_action = obs.prev_action.to(device_, torch::kLong);
  }
  // Undefined stays undefined (every row acts): the policies then update their whole state, as before rows
  // could wait, without a select over it per step.
  if (obs.active.defined()) {
    if (obs.active.sizes().vec() != std::vector<int64_t>{B}) fail("observation", "", "active", "expected [B]");
    o.active = obs.active.to(device_, torch::kBool);
  }
  if (options_.modality == "language_only") {
    if (o.candidates.defined()) o.candidates = torch::zeros_like(o.candidates);
    o.rgb = torch::zeros_like(o.rgb);
    o.depth = torch::zeros_like(o.depth);
    o.view_heading = torch::zeros_like(o.view_heading);
    o.pose = torch::zeros_like(o.pose);
  }
  return o;
}

void Policy::reset_rows(int64_t batch) {
  row_steps_ = torch::zeros({batch}, torch::TensorOptions().dtype(torch::kLong).device(device_));
  steps_ = 0;
}

void Policy::advance_rows(const torch::Tensor& active) {
  row_steps_ = active.defined() ? row_steps_ + active.to(torch::kLong) : row_steps_ + 1;
  ++steps_;
}

torch::Tensor Policy::keep_inactive(const torch::Tensor& active, const torch::Tensor& updated, const torch::Tensor& old) {
  if (!active.defined()) return updated;
  std::vector<int64_t> shape(static_cast<size_t>(updated.dim()), 1);
  shape[0] = active.size(0);
  return torch::where(active.view(shape), updated, old);
}

torch::Tensor Policy::query_steps(const TrajectoryBatch& b) const {
  if (b.query_step.defined()) return b.query_step.to(device_, torch::kLong);
  const int64_t T = b.step_mask.size(1);
  auto len = b.step_mask.sum(1, true).to(torch::kLong);  // [B, 1]
  auto t = torch::arange(T, torch::TensorOptions().dtype(torch::kLong).device(device_)).view({1, T});
  auto hi = torch::minimum(t + options_.k, (len - 1).clamp_min(0));  // [B, T]
  auto u = torch::rand(hi.sizes(), torch::TensorOptions().device(device_));
  return torch::minimum((u * (hi + 1).to(torch::kFloat32)).floor().to(torch::kLong), hi);
}

std::shared_ptr<Policy> make_policy(const PolicyOptions& options) {
  validate(options);
  apply_torch_threads();
  std::shared_ptr<Policy> p;
  if (options.type == "isr") p = std::make_shared<IsrPolicy>(options);
  else if (options.type == "seq2seq") p = std::make_shared<Seq2SeqPolicy>(options);
  else if (options.type == "cma") p = std::make_shared<CmaPolicy>(options);
  else if (options.type == "history") p = std::make_shared<HistoryPolicy>(options);
  else fail("", "model", "type", "unknown policy type '" + options.type + "'");
  p->set_device(parse_device(options.device));
  return p;
}

}  // namespace rvinav::model
