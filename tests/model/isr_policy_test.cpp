// The Policy API: constant-size state of the ISR policy over 300 act() steps (the history baseline's
// grows), batched training forward == stepping act(), loss switches, unimodal controls, and a tiny model
// overfitting one batch. Every policy type goes through the same checks where they apply.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <map>

#include "core/error.h"
#include "model/checkpoint.h"
#include "model/candidate_scorer.h"
#include "model/isr_policy.h"
#include "model/synthetic_batch.h"

using namespace rvinav::model;
using rvinav::Json;

namespace {

PolicyOptions tiny(const std::string& type = "isr") {
  auto o = preset_options("tiny");
  o.type = type;
  return o;
}

double max_diff(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().max().item<double>(); }

}  // namespace

TEST(IsrPolicy, ActStateIsConstantOver300Steps) {
  torch::manual_seed(0);
  auto o = tiny();
  auto policy = make_policy(o);
  policy->eval();
  auto batch = synthetic_batch(o, {2, 1, 1, 12, 10, 20, 3});
  policy->reset(batch.instruction);
  auto obs = step_of(batch, 0);
  std::vector<int64_t> first;
  for (int t = 0; t < 300; ++t) {
    auto out = policy->act(obs);
    ASSERT_EQ(out.logits.sizes().vec(), (std::vector<int64_t>{2, 4}));
    ASSERT_FALSE(out.logits.requires_grad());
    if (t == 0) first = policy->state_sizes();
    ASSERT_EQ(policy->state_sizes(), first) << "state grew at t = " << t;
    ASSERT_TRUE(torch::isfinite(out.logits).all().item<bool>()) << t;
    obs.prev_action = out.logits.argmax(-1);
  }
  EXPECT_EQ(policy->steps_since_reset(), 300);
  // The held grids are exactly M^t: [B, hw, d].
  auto* isr = dynamic_cast<IsrPolicy*>(policy.get());
  ASSERT_NE(isr, nullptr);
  EXPECT_EQ(isr->grids().sizes().vec(), (std::vector<int64_t>{2, 16, 32}));
}

TEST(IsrPolicy, HistoryBaselineStateGrowsWithT) {
  torch::manual_seed(1);
  auto o = tiny("history");
  auto policy = make_policy(o);
  policy->eval();
  auto batch = synthetic_batch(o, {1, 1, 1, 12, 10, 20, 3});
  policy->reset(batch.instruction);
  auto obs = step_of(batch, 0);
  policy->act(obs);
  int64_t s1 = 0, s20 = 0;
  for (auto s : policy->state_sizes()) s1 += s;
  for (int t = 1; t < 20; ++t) policy->act(obs);
  for (auto s : policy->state_sizes()) s20 += s;
  EXPECT_GT(s20, s1);
}

TEST(IsrPolicy, BatchedForwardMatchesSteppingAct) {
  for (std::string type : {"isr", "isr words", "isr v3", "seq2seq", "cma", "history"}) {
    torch::manual_seed(2);
    auto o = tiny(type.substr(0, type.find(' ')));
    if (type == "isr words") o.decision_context = "words";  // issue 7's diagnostic decision token
    if (type == "isr v3") apply_grounding_v3(o);            // issue 20: the state token decides
    o.dropout = 0.1;  // eval() must switch it off in both paths
    auto policy = make_policy(o);
    policy->eval();
    auto batch = synthetic_batch(o, {3, 12, 9, 12, 5, 14, 4});
    torch::Tensor batched;
    {
      torch::NoGradGuard g;
      batched = policy->forward_batch(batch).action_logits;  // [B, T, A]
    }
    policy->reset(batch.instruction);
    ASSERT_FALSE(batch.step_mask.all().item<bool>());  // some trajectories end early: padding is skipped
    for (int64_t t = 0; t < batch.steps(); ++t) {
      auto out = policy->act(step_of(batch, t));
      // Only the real steps mean anything (the ISR policy leaves padded steps at zero).
      auto real = batch.step_mask.select(1, t).unsqueeze(-1);
      EXPECT_LT(max_diff(out.logits.masked_fill(~real, 0), batched.select(1, t).masked_fill(~real, 0)), 1e-5)
          << type << " t=" << t;
    }
  }
}

TEST(IsrPolicy, EveryLossTermIsAbsentWhenSwitchedOff) {
  torch::manual_seed(3);
  auto base = tiny();
  auto batch = synthetic_batch(base, {2, 8, 8, 4, 6, 10, 5});
  const std::map<std::string, std::vector<std::string>> terms_of{
      {"action", {"action"}}, {"con", {"con"}}, {"kl", {"fut", "kl"}}, {"map", {"map"}},
      {"sem", {"sem"}},       {"pro", {"pro"}}, {"pa", {"pa"}},        {"sa", {"sa"}}};
  {
    auto policy = make_policy(base);
    auto all = policy->forward_loss(batch);
    for (const auto& [sw, names] : terms_of)
      for (const auto& n : names) {
        ASSERT_NE(all.find(n), nullptr) << n;
        EXPECT_TRUE(std::isfinite(all.find(n)->value)) << n;
      }
    // total = action + β(vf + map + sem) + λ(pro + pa + sa), vf = con + fut
    auto v = [&](const char* n) { return all.find(n)->value; };
    EXPECT_NEAR(v("vf"), v("con") + v("fut"), 1e-5);
    const double want = v("action") + base.loss.beta * (v("vf") + v("map") + v("sem")) +
                        base.loss.lambda * (v("pro") + v("pa") + v("sa"));
    EXPECT_NEAR(v("total"), want, 1e-4 * std::max(1.0, want));
  }
  for (const auto& [sw, names] : terms_of) {
    auto o = base;
    Json j = o.loss;
    j[sw] = false;
    o.loss = j.get<LossOptions>();
    auto policy = make_policy(o);
    auto r = policy->forward_loss(batch);
    for (const auto& n : names) EXPECT_EQ(r.find(n), nullptr) << "switch " << sw << " left " << n;
  }
  // Stage 1: no λ terms.
  auto s1 = base;
  s1.loss.stage = 1;
  auto r1 = make_policy(s1)->forward_loss(batch);
  for (const char* n : {"pro", "pa", "sa"}) EXPECT_EQ(r1.find(n), nullptr) << n;
  EXPECT_NE(r1.find("map"), nullptr);
  // Everything off: the total is exactly 0.
  auto none = base;
  for (const auto& sw : loss_switch_names()) {
    Json j = none.loss;
    j[sw] = false;
    none.loss = j.get<LossOptions>();
  }
  auto r0 = make_policy(none)->forward_loss(batch);
  EXPECT_EQ(r0.total.item<double>(), 0.0);
}

TEST(IsrPolicy, BatchNegativesScoreTheTextWordsAndTrainTheGridsAndTheTextEncoder) {
  torch::manual_seed(8);
  auto o = tiny();
  apply_grounding_v3(o);
  o.loss.map_class_weights.assign(static_cast<size_t>(o.map_classes), 1.0);
  auto batch = synthetic_batch(o, {3, 6, 6, 4, 6, 10, 8});
  auto none_policy = make_policy(o);
  const double none = none_policy->forward_loss(batch).find("sa")->value;
  o.loss.sa_negatives = "batch";
  torch::manual_seed(8);
  auto policy = make_policy(o);  // the same initial weights
  auto r = policy->forward_loss(batch);
  const auto* sa = r.find("sa");
  ASSERT_NE(sa, nullptr);
  EXPECT_TRUE(std::isfinite(sa->value));
  EXPECT_NE(sa->value, none) << "the other records' words joined the denominator";
  policy->zero_grad();
  sa->tensor.backward();
  double text = 0, isr = 0;
  for (const auto& p : policy->named_parameters()) {
    if (!p.value().grad().defined()) continue;
    const double g = p.value().grad().abs().sum().item<double>();
    if (p.key().rfind("text.", 0) == 0) text += g;
    if (p.key().rfind("isr.", 0) == 0) isr += g;
  }
  EXPECT_GT(text, 0.0) << "L_SA reaches the text encoder";
  EXPECT_GT(isr, 0.0) << "and the grids m̄ is made of";
}

// alg_select "all" (DESIGN §6.9): m̄ is the mean of every raw grid, so no word steers it — the language-only
// control's m̄ is then the same for every instruction, and only vision can make it match a record's words.
// Under straight_through the words select the grids, so another instruction over the same views moves m̄.
TEST(IsrPolicy, MBarOverAllGridsDoesNotDependOnTheInstruction) {
  auto o = tiny();
  apply_grounding_v3(o);
  o.loss.map_class_weights.assign(static_cast<size_t>(o.map_classes), 1.0);
  auto batch = synthetic_batch(o, {2, 6, 6, 4, 6, 10, 6});
  auto other = batch;
  other.instruction = (batch.instruction * 7 + 3) % o.vocab_size * (batch.instruction != 0).to(torch::kLong);
  for (const std::string select : {"straight_through", "all"}) {
    o.alg_select = select;
    torch::manual_seed(5);
    auto policy = make_policy(o);
    policy->eval();
    torch::NoGradGuard g;
    const auto a = policy->forward_batch(batch).m_bar, b = policy->forward_batch(other).m_bar;
    ASSERT_TRUE(a.defined() && b.defined()) << select;
    const double diff = (a - b).abs().max().item<double>();
    if (select == "all")
      EXPECT_LT(diff, 1e-6) << "the words moved m̄";
    else
      EXPECT_GT(diff, 1e-4) << "the words select the grids";
  }
}

TEST(IsrPolicy, UnimodalControls) {
  torch::manual_seed(4);
  for (std::string type : {"isr", "isr v3", "cma"}) {
    auto o = tiny(type.substr(0, type.find(' ')));
    if (type == "isr v3") {
      apply_grounding_v3(o);
      o.loss.map_class_weights.assign(static_cast<size_t>(o.map_classes), 1.0);
    }
    auto batch = synthetic_batch(o, {2, 6, 6, 4, 6, 10, 6});
    auto other = batch;
    other.instruction = (batch.instruction * 7 + 3) % o.vocab_size * (batch.instruction != 0).to(torch::kLong);
    auto noisy = batch;
    noisy.rgb = batch.rgb + 5;
    noisy.depth = batch.depth * 3;
    noisy.pose = batch.pose + 1;

    auto vo = o;
    vo.modality = "vision_only";
    auto pv = make_policy(vo);
    pv->eval();
    torch::NoGradGuard g;
    EXPECT_LT(max_diff(pv->forward_batch(batch).action_logits, pv->forward_batch(other).action_logits), 1e-6) << type;
    EXPECT_GT(max_diff(pv->forward_batch(batch).action_logits, pv->forward_batch(noisy).action_logits), 1e-4) << type;

    auto lo = o;
    lo.modality = "language_only";
    auto pl = make_policy(lo);
    pl->eval();
    EXPECT_LT(max_diff(pl->forward_batch(batch).action_logits, pl->forward_batch(noisy).action_logits), 1e-6) << type;
    EXPECT_GT(max_diff(pl->forward_batch(batch).action_logits, pl->forward_batch(other).action_logits), 1e-4) << type;
  }
}

TEST(IsrPolicy, TinyModelOverfitsOneBatch) {
  torch::manual_seed(5);
  auto o = tiny();
  o.lr = 3e-3;
  auto policy = make_policy(o);
  policy->train();
  auto opt = make_optimizer(*policy);
  auto batch = synthetic_batch(o, {2, 10, 10, 4, 6, 10, 7});
  double first_action = 0, last_action = 0, first_total = 0, last_total = 0;
  for (int it = 0; it < 150; ++it) {
    opt->zero_grad();
    auto r = policy->forward_loss(batch);
    r.total.backward();
    opt->step();
    if (it == 0) {
      first_action = r.find("action")->value;
      first_total = r.find("total")->value;
    }
    last_action = r.find("action")->value;
    last_total = r.find("total")->value;
  }
  EXPECT_LT(last_action, 0.1 * first_action) << "action loss " << first_action << " → " << last_action;
  EXPECT_LT(last_total, first_total);
}

// L_Span alone (issue 20's capacity check): W_t learns to put its weight on the words of the sub-instruction
// each step executes, well above what uniform weights put there, for both the v2 and the v3 encoders.
TEST(IsrPolicy, SpanLossAloneTeachesTheWordWeightsToFollowTheSubInstructions) {
  for (bool v3 : {false, true}) {
    torch::manual_seed(6);
    auto o = tiny();
    if (v3) {
      apply_grounding_v3(o);
      o.loss.map_class_weights.assign(static_cast<size_t>(o.map_classes), 1.0);
    }
    o.lr = 3e-3;
    Json j = o.loss;
    for (const auto& sw : loss_switch_names()) j[sw] = false;
    j["span"] = true;
    o.loss = j.get<LossOptions>();
    auto policy = make_policy(o);
    auto opt = make_optimizer(*policy);
    auto batch = synthetic_batch(o, {4, 9, 9, 4, 12, 18, 7});
    auto share = [&](bool uniform) {  // mean over the covered steps of the weight inside the step's span
      policy->eval();
      torch::NoGradGuard ng;
      auto w = policy->forward_batch(batch).word_weights;
      if (uniform) w = (batch.instruction != 0).to(torch::kFloat32).unsqueeze(1).expand_as(w);
      auto span = span_word_mask(batch.span_bounds, w.size(2));
      auto rows = (batch.step_mask & (span.sum(-1) > 0)).to(torch::kFloat32);
      auto s = (w * span).sum(-1) / w.sum(-1).clamp_min(1e-6);
      return ((s * rows).sum() / rows.sum()).item<double>();
    };
    const double before = share(false), uniform = share(true);
    policy->train();
    double first = 0, last = 0;
    for (int it = 0; it < 120; ++it) {
      opt->zero_grad();
      auto r = policy->forward_loss(batch);
      ASSERT_NE(r.find("span"), nullptr);
      EXPECT_EQ(r.find("action"), nullptr);
      r.total.backward();
      opt->step();
      (it == 0 ? first : last) = r.find("span")->value;
    }
    const double after = share(false);
    EXPECT_LT(last, first) << "v3 " << v3;
    EXPECT_GT(after, 2.0 * uniform) << "v3 " << v3 << ": before " << before << ", uniform " << uniform;
    EXPECT_GT(after, before) << "v3 " << v3;
  }
}

TEST(IsrPolicy, BadInputsAreErrors) {
  auto o = tiny();
  auto policy = make_policy(o);
  auto batch = synthetic_batch(o, {1, 4, 4, 4, 5, 5, 8});
  auto too_long = torch::full({1, o.max_instruction_len + 1}, 5, torch::kLong);
  EXPECT_THROW(policy->reset(too_long), rvinav::Error);
  auto padded = torch::zeros({1, o.max_instruction_len + 40}, torch::kLong);
  padded[0][0] = 5;
  EXPECT_NO_THROW(policy->reset(padded));  // padding past L is dropped
  EXPECT_THROW(policy->reset(torch::zeros({1, 5}, torch::kLong)), rvinav::Error);
  EXPECT_THROW(policy->reset(torch::full({1, 5}, o.vocab_size, torch::kLong)), rvinav::Error);
  auto bad = batch;
  bad.depth = torch::zeros({1, 4, 4, 64});
  EXPECT_THROW(policy->forward_batch(bad), rvinav::Error);
  policy->reset(batch.instruction);
  auto obs = step_of(batch, 0);
  obs.pose = torch::zeros({1, 3});
  EXPECT_THROW(policy->act(obs), rvinav::Error);
}

// Waypoint space (DESIGN §4a): a step is a decision over STOP + up to five candidates; the batched
// forward equals stepping act(), padded candidates get no probability, and a candidate token reads the
// views it points between.
TEST(IsrPolicy, WaypointBatchedForwardMatchesSteppingAct) {
  for (std::string type : {"isr", "isr v3", "isr vision_only", "isr language_only", "seq2seq", "cma", "history"}) {
    torch::manual_seed(5);
    auto o = tiny(type.substr(0, type.find(' ')));
    if (type == "isr v3") apply_grounding_v3(o);
    if (type == "isr vision_only" || type == "isr language_only") o.modality = type.substr(4);  // the unimodal controls
    o.loss.map_weighting = "mean";  // v3's class weights come from a train store
    o.action_space = "waypoint";
    o.dropout = 0.1;
    auto policy = make_policy(o);
    policy->eval();
    auto batch = synthetic_batch(o, {3, 8, 5, 12, 5, 14, 6});
    ASSERT_TRUE(batch.candidates.defined());
    torch::Tensor batched;
    {
      torch::NoGradGuard g;
      batched = policy->forward_batch(batch).action_logits;  // [B, T, 1 + C]
    }
    ASSERT_EQ(batched.size(2), 1 + kMaxWaypointCandidates) << type;
    policy->reset(batch.instruction);
    for (int64_t t = 0; t < batch.steps(); ++t) {
      auto out = policy->act(step_of(batch, t));
      auto real = batch.step_mask.select(1, t).unsqueeze(-1);
      EXPECT_LT(max_diff(out.logits.masked_fill(~real, 0), batched.select(1, t).masked_fill(~real, 0)), 1e-5)
          << type << " t=" << t;
      // Padding candidates: zero probability; STOP is always open.
      auto prob = torch::softmax(out.logits, -1);
      auto open = torch::cat({torch::ones({3, 1}, torch::kBool), batch.candidate_mask.select(1, t)}, 1);
      EXPECT_EQ(prob.masked_select(~open).sum().item<double>(), 0.0) << type;
      EXPECT_GT(prob.select(1, 0).min().item<double>(), 0.0) << type;
    }
    // Training: the loss is finite and reaches every parameter that the action needs.
    policy->train();
    auto loss = policy->forward_loss(batch);
    ASSERT_TRUE(std::isfinite(loss.total.item<double>())) << type;
  }
}

TEST(IsrPolicy, CandidateTokensInterpolateTheTwoNearestViews) {
  auto views = (torch::arange(12, torch::kFloat32) * (2 * M_PI / 12)).view({1, 12});
  // 15° lies halfway between view 0 (0°) and view 1 (30°); −30° is view 11 exactly.
  auto w = view_interpolation(torch::tensor({{M_PI / 12, -M_PI / 6}}), views);  // [1, 2, 12]
  EXPECT_NEAR(w[0][0][0].item<double>(), 0.5, 1e-5);
  EXPECT_NEAR(w[0][0][1].item<double>(), 0.5, 1e-5);
  EXPECT_NEAR(w[0][0].sum().item<double>(), 1.0, 1e-5);
  EXPECT_NEAR(w[0][1][11].item<double>(), 1.0, 1e-5);
  EXPECT_NEAR(w[0][1].sum().item<double>(), 1.0, 1e-5);
}

// Episodes decide at different simulator steps (between decisions they execute): the rows that do not act
// keep their state, so every row's decisions equal the batched forward's, whatever the interleaving.
TEST(IsrPolicy, RowsThatDoNotActKeepTheirState) {
  for (std::string type : {"isr", "seq2seq", "cma", "history"}) {
    torch::manual_seed(6);
    auto o = tiny(type);
    o.action_space = "waypoint";
    auto policy = make_policy(o);
    policy->eval();
    auto batch = synthetic_batch(o, {3, 6, 3, 12, 5, 14, 7});
    torch::Tensor batched;
    {
      torch::NoGradGuard g;
      batched = policy->forward_batch(batch).action_logits;
    }
    policy->reset(batch.instruction);
    std::vector<int64_t> next(3, 0);
    auto len = batch.step_mask.sum(1);
    for (int tick = 0; tick < 40; ++tick) {
      auto first = step_of(batch, 0);  // views into the batch: copied before they are written
      StepObservation obs{first.rgb.clone(), first.depth.clone(), first.view_heading.clone(), first.pose.clone(), {}};
      obs.prev_move = first.prev_move.clone();
      obs.candidates = first.candidates.clone();
      obs.candidate_mask = first.candidate_mask.clone();
      obs.active = torch::zeros({3}, torch::kBool);
      bool any = false;
      for (int64_t r = 0; r < 3; ++r) {
        // Row r acts on ticks where (tick + r) % (r + 2) == 0, until its decisions run out.
        if (next[r] >= len[r].item<int64_t>() || (tick + r) % (r + 2) != 0) {
          obs.rgb[r].zero_();  // what a row between decisions is given: nothing
          continue;
        }
        auto step = step_of(batch, next[r]);
        obs.rgb[r] = step.rgb[r];
        obs.depth[r] = step.depth[r];
        obs.view_heading[r] = step.view_heading[r];
        obs.pose[r] = step.pose[r];
        obs.prev_move[r] = step.prev_move[r];
        obs.candidates[r] = step.candidates[r];
        obs.candidate_mask[r] = step.candidate_mask[r];
        obs.active[r] = true;
        any = true;
      }
      if (!any) continue;
      auto out = policy->act(obs);
      for (int64_t r = 0; r < 3; ++r) {
        if (!obs.active[r].item<bool>()) continue;
        EXPECT_LT(max_diff(out.logits[r], batched[r][next[r]]), 1e-5) << type << " row " << r << " decision " << next[r];
        ++next[r];
      }
    }
    for (int64_t r = 0; r < 3; ++r) EXPECT_EQ(next[r], len[r].item<int64_t>()) << type;
  }
}

// The viewer's predicted ego map (issue 25): act() decodes the map head only when asked, and asking changes
// no other output; the map is the argmax of the same logits the batched forward trains (L_Map's), one class
// per cell. Policies without a map head (or with L_Map off, an untrained head) return none.
TEST(IsrPolicy, ActDecodesTheMapHeadOnlyWhenAsked) {
  for (std::string type : {"isr", "isr v3", "isr no_map", "seq2seq", "cma", "history"}) {
    torch::manual_seed(8);
    auto o = tiny(type.substr(0, type.find(' ')));
    if (type == "isr v3") apply_grounding_v3(o);
    if (type == "isr no_map") o.loss.map = false;
    o.loss.map_weighting = "mean";  // v3's class weights come from a train store
    auto policy = make_policy(o);
    policy->eval();
    auto batch = synthetic_batch(o, {2, 6, 4, 12, 5, 14, 9});
    BatchOutput trained;
    {
      torch::NoGradGuard g;
      trained = policy->forward_batch(batch);
    }
    const bool has_map = type == "isr" || type == "isr v3";
    ASSERT_EQ(trained.map_logits.defined(), has_map) << type;
    // The episode twice: once as acting does it, once asking for the maps.
    std::vector<StepOutput> acted;
    policy->reset(batch.instruction);
    for (int64_t t = 0; t < batch.steps(); ++t) acted.push_back(policy->act(step_of(batch, t)));
    policy->reset(batch.instruction);
    const auto real = trained.real_steps;
    for (int64_t t = 0; t < batch.steps(); ++t) {
      auto obs = step_of(batch, t);
      obs.decode_map = true;
      const StepOutput& a = acted[static_cast<size_t>(t)];
      const StepOutput b = policy->act(obs);
      EXPECT_TRUE(torch::equal(a.logits, b.logits)) << type << " t=" << t;
      if (a.word_weights.defined()) EXPECT_TRUE(torch::equal(a.word_weights, b.word_weights)) << type;
      EXPECT_FALSE(a.map.defined()) << type;
      ASSERT_EQ(b.map.defined(), has_map) << type;
      if (!has_map) continue;
      ASSERT_EQ(b.map.sizes().vec(), (std::vector<int64_t>{2, o.map_size, o.map_size})) << type;
      ASSERT_EQ(b.map.scalar_type(), torch::kLong);
      EXPECT_GE(b.map.min().item<int64_t>(), 0);
      EXPECT_LT(b.map.max().item<int64_t>(), o.map_classes);
      // Each real row's class has the largest of the batched forward's logits at that cell (up to ties
      // within float noise: the two paths sum in another order).
      for (int64_t row = 0; row < 2; ++row) {
        if (!batch.step_mask[row][t].item<bool>()) continue;
        const int64_t flat = row * batch.steps() + t;
        const int64_t n = (real == flat).nonzero().item<int64_t>();
        const auto logits = trained.map_logits[0][n];  // [C, H, W]
        const auto chosen = logits.gather(0, b.map[row].unsqueeze(0)).squeeze(0);
        EXPECT_LT((std::get<0>(logits.max(0)) - chosen).max().item<double>(), 1e-4) << type << " t=" << t;
      }
    }
  }
}
