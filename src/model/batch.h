#pragma once
// Tensors exchanged with the policies: a batch of padded trajectories for training (B × T, trajectories
// left-aligned, step_mask marks the real steps), one step's observation for inference, and the outputs.
// Frames and units as DESIGN §4: poses start-relative, metres and radians.
#include <torch/torch.h>

#include <string>

namespace rvinav::model {

struct TrajectoryBatch {
  torch::Tensor rgb;            // [B, T, K, rgb_dim] frozen-encoder features (fp16 or fp32)
  torch::Tensor depth;          // [B, T, K, depth_dim]
  torch::Tensor view_heading;   // [B, T, K] radians, each view's heading relative to the agent's
  torch::Tensor pose;           // [B, T, 4] (x, y, sin θ, cos θ), start-relative, metres
  torch::Tensor prev_action;    // [B, T] int64, −1 = none (step 0); low-level space
  // Waypoint space (DESIGN §4a), where a step is a decision: the executed previous move (sin, cos of the
  // turn, planar metres moved, STOP flag; all 0 at step 0), and the candidates (relative heading in rad,
  // distance in metres; C = kMaxWaypointCandidates, padded) with their mask.
  torch::Tensor prev_move;       // [B, T, 4]
  torch::Tensor candidates;      // [B, T, C, 2]
  torch::Tensor candidate_mask;  // [B, T, C] bool, true = a real candidate
  torch::Tensor expert_action;  // [B, T] int64 labels (waypoint space: 0 STOP, 1 + i candidate i)
  torch::Tensor step_mask;      // [B, T] bool, true = real step
  torch::Tensor ego_map;        // [B, T, H, W] int64 category 0..C−1, −1 = never observed
  torch::Tensor vsp_presence;   // [B, T, K, vsp_categories] 0/1
  torch::Tensor vsp_area;       // [B, T, K, vsp_categories] fraction of the view's pixels, [0, 1]
  torch::Tensor progress;       // [B, T] d_t = clip(d(pos_t) / d0, 0, 1)
  torch::Tensor pano_rgb;       // [B, T, rgb_dim] pooled panorama RGB feature (VI targets)
  torch::Tensor position;       // [B, T, 2] planar start-relative position, metres (the 0.3 m rule)
  torch::Tensor instruction;    // [B, L] int64 token ids, 0 = <pad>
  torch::Tensor label_landmark;     // [B, L] 0/1 component labels (lang layer)
  torch::Tensor label_scene;        // [B, L]
  torch::Tensor label_action;       // [B, L]
  torch::Tensor label_orientation;  // [B, L]
  torch::Tensor label_other;        // [B, L]
  // [B, T, 2] int64 [start, end) word range of the gold sub-instruction the step executes (its span's
  // step range; the union where two adjacent spans share a step), (0, 0) on the steps no span covers.
  // L_Span's target (DESIGN §6.8), kept as bounds: only that loss expands it to words (span_word_mask).
  torch::Tensor span_bounds;
  torch::Tensor query_step;     // optional [B, T] int64 VI query t' per step; sampled when undefined

  int64_t batch_size() const { return rgb.size(0); }
  int64_t steps() const { return rgb.size(1); }
  int64_t views() const { return rgb.size(2); }
  // Every defined tensor moved to `device` (floats as float32, indices as int64, masks as bool).
  TrajectoryBatch to(const torch::Device& device) const;
};

// span_bounds [B, T, 2] → [B, T, words] float, 1 on the words of each step's span (its first `words`).
torch::Tensor span_word_mask(const torch::Tensor& span_bounds, int64_t words);

// Throws Error naming the field when a shape or dtype is wrong. `need_targets`: the loss targets must be
// present too (training), otherwise only the inputs are checked.
void validate_batch(const TrajectoryBatch& b, int64_t rgb_dim, int64_t depth_dim, bool need_targets,
                    const std::string& source = "batch");

struct StepObservation {
  torch::Tensor rgb;           // [B, K, rgb_dim]
  torch::Tensor depth;         // [B, K, depth_dim]
  torch::Tensor view_heading;  // [B, K]
  torch::Tensor pose;          // [B, 4]
  torch::Tensor prev_action;   // [B] int64, −1 at step 0 (low-level space)
  torch::Tensor prev_move;       // [B, 4] waypoint space, as in TrajectoryBatch
  torch::Tensor candidates;      // [B, C, 2]
  torch::Tensor candidate_mask;  // [B, C] bool
  // [B] bool, true = this row acts now (undefined: all). The others keep their state and step counter: in
  // the waypoint space episodes decide at different simulator steps, between decisions they execute.
  torch::Tensor active;
  // Also decode the map head at this step (StepOutput::map): one more decoder pass, which only the viewer's
  // step records want (`eval --record-steps`); acting never needs it.
  bool decode_map = false;
};

struct StepOutput {
  torch::Tensor logits;    // [B, A]
  torch::Tensor progress;  // [B] p̂_t (undefined when the policy has no progress head)
  torch::Tensor affinity;  // [B, L, hw] ISR only: last cross-attention, head-averaged
  torch::Tensor word_weights;  // [B, L] W_t of this step (policies with the progress tracker), 0 on pads
  // [B, H, W] int64 argmax over the map head's C classes of this step's SLI logits (the L_Map target's
  // classes: 0 free, else mpcat40), on the policy's device. Only with obs.decode_map and a map head that
  // L_Map trains (the ISR policy with loss.map on); undefined otherwise.
  torch::Tensor map;
};

// What forward_batch computes; heads whose loss is switched off are left undefined.
struct BatchOutput {
  torch::Tensor action_logits;   // [B, T, A]
  torch::Tensor progress;        // [B, T]
  torch::Tensor word_weights;    // [B, T, L] W_t
  torch::Tensor affinity;        // [B, T, L, hw]
  torch::Tensor map_logits;      // [B, T, C, H, W], or [1, N, C, H, W] when real_steps is defined
  // [N] int64 b·T + t of the real steps, when map_logits holds only those (the ISR policy: the largest
  // output, 40 KB per step, is not unpacked to the padded B × T just to be masked).
  torch::Tensor real_steps;
  torch::Tensor vsp_presence;    // [B, T, K, cats] logits
  torch::Tensor vsp_area;        // [B, T, K, cats] logits
  torch::Tensor query_step;      // [B, T] t' used for VI
  torch::Tensor vq;              // [B, T, d] v^q
  torch::Tensor v_pano;          // [B, T, d] projected panorama features v_i
  torch::Tensor v_hat;           // [B, T, d] imagined features (z ~ posterior)
  torch::Tensor prior_mu, prior_logvar, post_mu, post_logvar;  // [B, T, z]
  torch::Tensor pa_logits;       // [B, T, L] position-alignment logits (pads not yet masked)
  torch::Tensor m_bar;           // [B, T, d] mean of the selected grids
  torch::Tensor fused_words;     // [B, T, L, d] x̂
  torch::Tensor word_pad;        // [B, L] bool, true = pad (after the modality switch)
  // Diagnostics (ISR policy, eval mode only: show grounding's grid diversity and word-order checks).
  torch::Tensor grids;           // [B, T, hw, d] M^t
  torch::Tensor text_words;      // [B, L, d] instruction encoder outputs
};

}  // namespace rvinav::model
