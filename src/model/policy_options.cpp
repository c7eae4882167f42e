#include "model/policy_options.h"

#include <cmath>
#include <set>

#include "core/error.h"

namespace rvinav::model {
namespace {

// Strict field reading: keys that the struct does not know are typos, not silently ignored options.
template <class T>
void read_field(const Json& j, const char* key, T& value, std::set<std::string>& seen) {
  seen.insert(key);
  auto it = j.find(key);
  if (it != j.end()) value = it->template get<T>();
}

void reject_unknown(const Json& j, const std::set<std::string>& seen, const std::string& what) {
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!seen.count(it.key())) fail("", what, it.key(), "unknown option");
}

}  // namespace

void to_json(Json& j, const LossOptions& o) {
  j = Json{{"stage", o.stage},         {"action", o.action},       {"con", o.con},
           {"kl", o.kl},               {"map", o.map},             {"sem", o.sem},
           {"pro", o.pro},             {"pa", o.pa},               {"sa", o.sa},
           {"beta", o.beta},           {"lambda", o.lambda},       {"gamma_iw", o.gamma_iw},
           {"tau", o.tau},             {"kl_weight", o.kl_weight}, {"neg_radius", o.neg_radius},
           {"alg_tau", o.alg_tau},     {"alpha_pos", o.alpha_pos}, {"alpha_neg", o.alpha_neg},
           {"alg_priority", o.alg_priority}};
  // Written only when not the default (run keys of the records made before the switch stay the same).
  if (o.map_weighting != "mean") j["map_weighting"] = o.map_weighting;
  if (o.span) j["span"] = true;
  if (o.sa_negatives != "none") j["sa_negatives"] = o.sa_negatives;
  if (!o.map_class_weights.empty()) j["map_class_weights"] = o.map_class_weights;
}

void from_json(const Json& j, LossOptions& o) {
  std::set<std::string> s;
  read_field(j, "stage", o.stage, s);
  read_field(j, "action", o.action, s);
  read_field(j, "con", o.con, s);
  read_field(j, "kl", o.kl, s);
  read_field(j, "map", o.map, s);
  read_field(j, "sem", o.sem, s);
  read_field(j, "pro", o.pro, s);
  read_field(j, "pa", o.pa, s);
  read_field(j, "sa", o.sa, s);
  read_field(j, "span", o.span, s);
  read_field(j, "beta", o.beta, s);
  read_field(j, "lambda", o.lambda, s);
  read_field(j, "gamma_iw", o.gamma_iw, s);
  read_field(j, "tau", o.tau, s);
  read_field(j, "kl_weight", o.kl_weight, s);
  read_field(j, "neg_radius", o.neg_radius, s);
  read_field(j, "alg_tau", o.alg_tau, s);
  read_field(j, "alpha_pos", o.alpha_pos, s);
  read_field(j, "alpha_neg", o.alpha_neg, s);
  read_field(j, "alg_priority", o.alg_priority, s);
  read_field(j, "map_weighting", o.map_weighting, s);
  read_field(j, "map_class_weights", o.map_class_weights, s);
  read_field(j, "sa_negatives", o.sa_negatives, s);
  reject_unknown(j, s, "model.loss");
}

void to_json(Json& j, const PolicyOptions& o) {
  j = Json{{"preset", o.preset},
           {"type", o.type},
           {"modality", o.modality},
           {"device", o.device},
           {"action_space", o.action_space},
           {"d", o.d},
           {"grid_h", o.grid_h},
           {"grid_w", o.grid_w},
           {"layers", o.layers},
           {"heads", o.heads},
           {"ffn_mult", o.ffn_mult},
           {"dropout", o.dropout},
           {"rgb_dim", o.rgb_dim},
           {"depth_dim", o.depth_dim},
           {"vocab_size", o.vocab_size},
           {"max_instruction_len", o.max_instruction_len},
           {"map_size", o.map_size},
           {"map_classes", o.map_classes},
           {"vsp_categories", o.vsp_categories},
           {"z_dim", o.z_dim},
           {"k", o.k},
           {"truncation", o.truncation},
           {"lr", o.lr},
           {"weight_decay", o.weight_decay},
           {"batch", o.batch},
           {"loss", o.loss}};
  // Written only when not the default, so every options hash (experiment run keys) made before the
  // switch existed is unchanged.
  if (o.decision_context != "all") j["decision_context"] = o.decision_context;
  const PolicyOptions v2;
  if (o.fusion != v2.fusion) j["fusion"] = o.fusion;
  if (o.word_position != v2.word_position) j["word_position"] = o.word_position;
  if (o.alg_select != v2.alg_select) j["alg_select"] = o.alg_select;
  if (o.progress_position != v2.progress_position) j["progress_position"] = o.progress_position;
  if (o.progress_head != v2.progress_head) j["progress_head"] = o.progress_head;
  if (o.progress_weights != v2.progress_weights) j["progress_weights"] = o.progress_weights;
  if (o.map_decoder != v2.map_decoder) j["map_decoder"] = o.map_decoder;
  if (o.grid_pos_scale != v2.grid_pos_scale) j["grid_pos_scale"] = o.grid_pos_scale;
}

void apply_grounding_v3(PolicyOptions& o) {
  o.fusion = "both_ways";
  o.word_position = "sinusoidal";
  o.alg_select = "straight_through";
  o.progress_position = true;
  o.map_decoder = "conv";
  o.grid_pos_scale = 1.0;
  o.loss.map_weighting = "class";
}

void from_json(const Json& j, PolicyOptions& o) {
  std::set<std::string> s;
  read_field(j, "preset", o.preset, s);
  read_field(j, "type", o.type, s);
  read_field(j, "modality", o.modality, s);
  read_field(j, "decision_context", o.decision_context, s);
  read_field(j, "device", o.device, s);
  read_field(j, "action_space", o.action_space, s);
  read_field(j, "fusion", o.fusion, s);
  read_field(j, "word_position", o.word_position, s);
  read_field(j, "alg_select", o.alg_select, s);
  read_field(j, "progress_position", o.progress_position, s);
  read_field(j, "progress_head", o.progress_head, s);
  read_field(j, "progress_weights", o.progress_weights, s);
  read_field(j, "map_decoder", o.map_decoder, s);
  read_field(j, "grid_pos_scale", o.grid_pos_scale, s);
  read_field(j, "d", o.d, s);
  read_field(j, "grid_h", o.grid_h, s);
  read_field(j, "grid_w", o.grid_w, s);
  read_field(j, "layers", o.layers, s);
  read_field(j, "heads", o.heads, s);
  read_field(j, "ffn_mult", o.ffn_mult, s);
  read_field(j, "dropout", o.dropout, s);
  read_field(j, "rgb_dim", o.rgb_dim, s);
  read_field(j, "depth_dim", o.depth_dim, s);
  read_field(j, "vocab_size", o.vocab_size, s);
  read_field(j, "max_instruction_len", o.max_instruction_len, s);
  read_field(j, "map_size", o.map_size, s);
  read_field(j, "map_classes", o.map_classes, s);
  read_field(j, "vsp_categories", o.vsp_categories, s);
  read_field(j, "z_dim", o.z_dim, s);
  read_field(j, "k", o.k, s);
  read_field(j, "truncation", o.truncation, s);
  read_field(j, "lr", o.lr, s);
  read_field(j, "weight_decay", o.weight_decay, s);
  read_field(j, "batch", o.batch, s);
  read_field(j, "loss", o.loss, s);
  reject_unknown(j, s, "model");
}

std::vector<std::string> preset_names() { return {"tiny", "cpu", "paper"}; }

PolicyOptions preset_options(const std::string& name) {
  PolicyOptions o;
  o.preset = name;
  if (name == "tiny") {
    // Tests: every module present at the smallest sizes; the SLI map is 8×8 instead of 32×32 so a
    // hand-made batch stays small.
    o.d = 32;
    o.grid_h = o.grid_w = 4;
    o.layers = 1;
    o.heads = 2;
    o.ffn_mult = 2;
    o.dropout = 0.0;
    o.vocab_size = 100;
    o.max_instruction_len = 32;
    o.map_size = 8;
    o.z_dim = 16;
    o.k = 5;
    o.lr = 1e-3;
    o.batch = 4;
  } else if (name == "cpu") {
    // defaults above
  } else if (name == "paper") {
    o.d = 512;
    o.grid_h = o.grid_w = 10;
    o.layers = 4;
    o.heads = 8;
    o.ffn_mult = 4;
    o.z_dim = 128;
    o.k = 20;
    o.map_size = 32;
    o.max_instruction_len = 160;
    o.lr = 1e-4;
    o.batch = 4;
  } else {
    fail("", "model", "preset", "unknown preset '" + name + "' (tiny|cpu|paper)");
  }
  return o;
}

PolicyOptions resolve_policy_options(const Json& section, const std::string& source) {
  if (!section.is_null() && !section.is_object()) fail(source, "model", "", "must be an object");
  std::string preset = "cpu";
  if (section.is_object() && section.contains("preset")) {
    if (!section["preset"].is_string()) fail(source, "model", "preset", "must be a string");
    preset = section["preset"].get<std::string>();
  }
  PolicyOptions o = preset_options(preset);
  // "grounding": "v3" turns every issue-20 switch on before the section's other keys apply (so one of
  // them can still be turned back off: the ablation rows).
  if (section.is_object() && section.contains("grounding")) {
    const Json& g = section["grounding"];
    if (!g.is_string() || (g != "v2" && g != "v3")) fail(source, "model", "grounding", "must be \"v2\" or \"v3\"");
    if (g == "v3") apply_grounding_v3(o);
  }
  if (section.is_object()) {
    Json merged = o;
    for (auto it = section.begin(); it != section.end(); ++it) {
      if (it.key() == "grounding") continue;
      if (it.key() == "loss" && it->is_object()) {
        for (auto l = it->begin(); l != it->end(); ++l) merged["loss"][l.key()] = *l;
      } else {
        merged[it.key()] = *it;
      }
    }
    try {
      o = merged.get<PolicyOptions>();
    } catch (const nlohmann::json::exception& e) {
      fail(source, "model", "", std::string("bad value: ") + e.what());
    } catch (const Error& e) {
      throw Error(source + ": " + e.what());
    }
  }
  validate(o, source);
  return o;
}

PolicyOptions resolve_policy_options(const Config& config, const std::string& section) {
  return resolve_policy_options(config.has(section) ? config.at(section) : Json::object(), "config");
}

void validate(const PolicyOptions& o, const std::string& source) {
  auto one_of = [&](const std::string& field, const std::string& v, std::initializer_list<const char*> ok) {
    std::string all;
    for (const char* s : ok) {
      if (v == s) return;
      all += (all.empty() ? "" : "|") + std::string(s);
    }
    fail(source, "model", field, "'" + v + "' is not one of " + all);
  };
  one_of("type", o.type, {"isr", "seq2seq", "cma", "history"});
  one_of("modality", o.modality, {"both", "vision_only", "language_only"});
  one_of("decision_context", o.decision_context, {"all", "words"});
  if (o.decision_context != "all" && o.type != "isr")
    fail(source, "model", "decision_context", "only the ISR policy has a decision token");
  if (o.decision_context == "words" && o.modality == "vision_only")
    fail(source, "model", "decision_context", "'words' needs the instruction (modality is vision_only)");
  one_of("action_space", o.action_space, {"low_level", "waypoint"});
  if (o.action_space == "waypoint" && o.decision_context == "words")
    fail(source, "model", "decision_context", "'words' has no waypoint-space form (the candidates attend to the words and grids)");
  one_of("fusion", o.fusion, {"words", "both_ways"});
  one_of("word_position", o.word_position, {"learned", "sinusoidal"});
  one_of("alg_select", o.alg_select, {"argmax", "straight_through", "all"});
  one_of("map_decoder", o.map_decoder, {"linear", "conv"});
  one_of("progress_head", o.progress_head, {"mlp", "monotone"});
  one_of("progress_weights", o.progress_weights, {"sigmoid", "softmax"});
  one_of("loss.map_weighting", o.loss.map_weighting, {"mean", "class"});
  check_range(source, "model.grid_pos_scale", o.grid_pos_scale, 0.0, 10.0);
  if (o.fusion == "both_ways" && o.decision_context == "words")
    fail(source, "model", "decision_context", "'words' is the v2 decision token's diagnostic (fusion is both_ways)");
  if (!o.loss.map_class_weights.empty() && static_cast<int>(o.loss.map_class_weights.size()) != o.map_classes)
    fail(source, "model", "loss.map_class_weights", "needs one weight per map class (" + std::to_string(o.map_classes) + ")");
  for (double w : o.loss.map_class_weights)
    if (!std::isfinite(w) || w < 0) fail(source, "model", "loss.map_class_weights", "weights must be finite and >= 0");
  one_of("loss.alg_priority", o.loss.alg_priority, {"scene", "action"});
  one_of("loss.sa_negatives", o.loss.sa_negatives, {"none", "batch"});
  if (o.device != "cpu" && o.device.rfind("cuda", 0) != 0)
    fail(source, "model", "device", "'" + o.device + "' is not cpu|cuda|cuda:N");
  check_range(source, "model.d", o.d, 4, 8192);
  check_range(source, "model.heads", o.heads, 1, 64);
  if (o.d % o.heads != 0) fail(source, "model", "heads", "d must be divisible by heads");
  if (o.d % 2 != 0) fail(source, "model", "d", "must be even (sinusoidal step embedding)");
  check_range(source, "model.grid_h", o.grid_h, 1, 64);
  check_range(source, "model.grid_w", o.grid_w, 1, 64);
  check_range(source, "model.layers", o.layers, 1, 32);
  check_range(source, "model.ffn_mult", o.ffn_mult, 1, 16);
  check_range(source, "model.dropout", o.dropout, 0.0, 0.9);
  check_range(source, "model.rgb_dim", o.rgb_dim, 1, 65536);
  check_range(source, "model.depth_dim", o.depth_dim, 1, 65536);
  check_range(source, "model.vocab_size", o.vocab_size, 2, 10000000);
  check_range(source, "model.max_instruction_len", o.max_instruction_len, 1, 4096);
  check_range(source, "model.map_size", o.map_size, 1, 1024);
  check_range(source, "model.map_classes", o.map_classes, 2, 1024);
  check_range(source, "model.vsp_categories", o.vsp_categories, 1, 1024);
  check_range(source, "model.z_dim", o.z_dim, 1, 8192);
  check_range(source, "model.k", o.k, 0, 100000);
  check_range(source, "model.truncation", o.truncation, 0, 100000);
  check_range(source, "model.lr", o.lr, 0.0, 10.0);
  check_range(source, "model.weight_decay", o.weight_decay, 0.0, 10.0);
  check_range(source, "model.batch", o.batch, 1, 100000);
  check_range(source, "model.loss.stage", o.loss.stage, 1, 2);
  check_range(source, "model.loss.tau", o.loss.tau, 1e-6, 100.0);
  check_range(source, "model.loss.alg_tau", o.loss.alg_tau, 1e-6, 100.0);
  check_range(source, "model.loss.gamma_iw", o.loss.gamma_iw, 0.0, 1000.0);
  check_range(source, "model.loss.neg_radius", o.loss.neg_radius, 0.0, 1000.0);
}

std::vector<std::string> architecture_fields() {
  return {"type",       "action_space", "d",           "grid_h",          "grid_w",
          "layers",     "heads",        "ffn_mult",    "rgb_dim",         "depth_dim",
          "vocab_size", "max_instruction_len",         "map_size",        "map_classes",
          "vsp_categories",             "z_dim",           "fusion",          "progress_position",
          "progress_head",              "progress_weights",  "map_decoder"};
}

}  // namespace rvinav::model
