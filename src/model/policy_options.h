#pragma once
// Options of every policy in the model layer (ISR policy and baselines) and of its losses, with the three
// presets of DESIGN §6 (`tiny`, `cpu`, `paper`). Aggregates with JSON to/from; no LibTorch here.
#include <string>
#include <vector>

#include "core/config.h"

namespace rvinav::model {

// Which loss terms are on and how they are weighted (DESIGN §6.4–§6.11; the paper's ablation switches).
struct LossOptions {
  int stage = 2;            // 1: L_Action + β(L_VF + L_Map + L_Sem); 2: adds λ(L_Pro + L_PA + L_SA)
  bool action = true;       // L_Action
  bool con = true;          // L_Con (VI contrastive, every query)
  bool kl = true;           // L_fut = InfoNCE(v̂) + kl_weight · KL(q || p), future queries only
  bool map = true;          // L_Map (SLI)
  bool sem = true;          // L_Sem (VSP)
  bool pro = true;          // L_Pro
  bool pa = true;           // L_PA
  bool sa = true;           // L_SA
  // L_Span (issue 20's capacity check, not the paper's): −log of W_t's share inside the step's gold
  // sub-instruction, on the steps a sub-instruction covers. Off by default; a λ term in either stage when on.
  bool span = false;
  double beta = 0.3;
  double lambda = 0.5;
  double gamma_iw = 3.2;    // inflection weight of L_Action (VLN-CE R2R value)
  double tau = 0.07;        // VI InfoNCE temperature
  double kl_weight = 0.5;
  double neg_radius = 0.3;  // metres: VI negatives this close to the query's position are left out
  double alg_tau = 0.07;
  double alpha_pos = 1.0;
  double alpha_neg = 2.0;
  std::string alg_priority = "scene";  // scene: X+ = landmark + scene words; action: action + orientation
  // L_Map (DESIGN §6.5): mean = the unweighted mean over the C channels (v2, teaches the all-free prior);
  // class = summed over classes with per-class weights from the train store's frequencies, which the
  // trainer fills into map_class_weights at the start of a run (and the checkpoint keeps).
  std::string map_weighting = "mean";
  std::vector<double> map_class_weights;
  // L_SA's denominator (DESIGN §6.9): none = the own instruction's words (the paper's; solvable from word
  // identity, so the language-only control matches the full model) | batch = also the other records' X+
  // words, all words taken from the text encoder (before fusion), so m̄ must tell its own landmarks apart.
  std::string sa_negatives = "none";
};

struct PolicyOptions {
  std::string preset = "cpu";           // the preset these options started from (informational)
  std::string type = "isr";             // isr | seq2seq | cma | history
  // all (DESIGN §6.7: fused words, grids and o^t) | words (issue 7's diagnostic: the fused words only).
  std::string decision_context = "all";
  std::string modality = "both";        // both | vision_only (instruction → padding) | language_only (obs zeroed)
  std::string device = "cpu";           // cpu | cuda | cuda:N
  std::string action_space = "low_level";
  // Grounding switches (issue 20; DESIGN §6.3, 6.5, 6.7–6.9). The defaults are the v2 model every
  // protocol v1/v2 record was measured with; `apply_grounding_v3` below turns them all on.
  std::string fusion = "words";          // words: words → grids, one learned decision token (v2);
                                         // both_ways: words ↔ [grids, o^t], the action from the state token
  std::string word_position = "learned"; // learned (std 0.02, v2) | sinusoidal (at the embeddings' scale)
  std::string alg_select = "argmax";     // argmax (no gradient to A, v2) | straight_through | all: m̄ is
                                         // the mean of every raw grid (no word selects; not part of v3)
  bool progress_position = false;        // the progress head also reads μ_t, W_t's mean word position
  std::string progress_head = "mlp";     // mlp: p̂ = MLP(pooled [, μ_t]) | monotone: p̂ decreasing in μ_t alone
  std::string progress_weights = "sigmoid";  // W_t per word: sigmoid (v2, v3) | softmax (one unit of mass over the words)
  std::string map_decoder = "linear";    // linear (per-grid linear + pixel shuffle, v2) | conv (+ a residual 3×3 conv)
  double grid_pos_scale = 0.02;          // init std of the grid positional embedding (1: the tokens' scale)
  int d = 128;                          // model width
  int grid_h = 6;                       // ISR grid rows (h)
  int grid_w = 6;                       // ISR grid columns (w)
  int layers = 2;                       // ISR / text / fusion / history transformer depth
  int heads = 4;
  int ffn_mult = 2;                     // FFN hidden = ffn_mult · d
  double dropout = 0.1;
  int rgb_dim = 256;                    // frozen encoder feature sizes (DESIGN §4)
  int depth_dim = 128;
  int vocab_size = 2504;                // VLN-CE R2R vocabulary size (incl. <pad>=0, <unk>=1)
  int max_instruction_len = 160;        // L
  int map_size = 32;                    // SLI target H = W (cells of 0.2 m)
  int map_classes = 41;                 // C
  int vsp_categories = 40;              // mpcat40 categories 1..40
  int z_dim = 64;                       // VI latent size
  int k = 20;                           // VI horizon
  int truncation = 0;                   // steps of backprop through the recursion; 0 = the whole trajectory
  double lr = 1e-4;
  double weight_decay = 0.01;
  int batch = 8;
  LossOptions loss;
};

// The issue-20 grounding switches all on (fusion both_ways, sinusoidal word positions, straight-through
// ALG, μ_t in the progress head, conv map decoder with the class-weighted loss, grid positions at full scale).
void apply_grounding_v3(PolicyOptions& o);

void to_json(Json& j, const LossOptions& o);
void from_json(const Json& j, LossOptions& o);  // strict: unknown keys throw
void to_json(Json& j, const PolicyOptions& o);
void from_json(const Json& j, PolicyOptions& o);  // strict: unknown keys throw

std::vector<std::string> preset_names();
PolicyOptions preset_options(const std::string& name);  // throws Error for an unknown name

// Options from a JSON section: starts from section["preset"] (default `cpu`), then every key present in
// the section overrides the preset's value (`--set model.d=64`). Validates ranges; `source` names the
// file or flag in errors.
PolicyOptions resolve_policy_options(const Json& section, const std::string& source = "config");
PolicyOptions resolve_policy_options(const Config& config, const std::string& section = "model");

// Throws Error naming the field when a value is out of range or inconsistent (d % heads, …).
void validate(const PolicyOptions& o, const std::string& source = "options");

// Fields that fix the shapes of the weights; a checkpoint refuses to load when any of these differ.
std::vector<std::string> architecture_fields();

}  // namespace rvinav::model
