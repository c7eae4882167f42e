#include "train/collector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "lang/vocab.h"
#include "model/policy.h"
#include "scene/scene_io.h"
#include "test_scenes.h"
#include "test_support.h"
#include "model/checkpoint.h"
#include "core/json_io.h"
#include "task/evaluator.h"
#include "task/objectnav_episode.h"
#include "train/batch_builder.h"
#include "train/checkpoint_agent.h"
#include "train/communicator.h"
#include "train/dagger.h"
#include "train/rollout_agent.h"
#include "train/trajectory_recording.h"
#include "train/trajectory_store.h"
#include "render/vsp_labels.h"
#include "train/validation.h"
#include "two_ranks.h"

using namespace rvinav;
namespace fs = std::filesystem;

namespace {

// The two-room scene on disk, three bedroom → kitchen episodes, a 4-view 32 px simulator and randomly
// initialised (frozen) encoders: everything collection needs, small enough for a unit test.
struct Fixture {
  fs::path root;
  std::vector<EvalEpisode> episodes;
  SimConfig sim_cfg;
  std::unique_ptr<FrozenEncoders> encoders;
};

const Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    x.root = test::scratch_dir("collector");
    save_scene(test::two_room_scene(), (x.root / "scene_datasets" / "test").string());
    std::string text = "Walk out of the bedroom and turn right. Stop next to the counter in the kitchen.";
    Vocab vocab = Vocab::build({text});
    const double starts[][3] = {{1.0, 1.0, 0.0}, {2.5, 0.6, 1.5}, {2.0, 2.0, -2.0}};
    const double goals[][2] = {{7.0, 2.0}, {6.5, 3.5}, {6.0, 0.8}};
    for (int i = 0; i < 3; ++i) {
      EvalEpisode e;
      e.episode_id = std::to_string(i + 1);
      e.scene_id = "test/test_two_rooms/test_two_rooms.glb";
      e.start_position = test::at(starts[i][0], starts[i][1]);
      e.start_heading = starts[i][2];
      e.goals = {test::at(goals[i][0], goals[i][1])};
      e.success_distance = 0.5;
      e.reference = {e.start_position, e.goals[0]};
      e.instruction_text = text;
      e.instruction_tokens = vocab.encode(text, 200);
      x.episodes.push_back(e);
    }
    x.sim_cfg.num_views = 4;
    x.sim_cfg.camera.width = x.sim_cfg.camera.height = 32;
    torch::manual_seed(0);
    model::CnnEncoderOptions rgb{3, 16, 8}, depth{1, 8, 8};
    x.encoders = std::make_unique<FrozenEncoders>(std::make_unique<model::CnnImageEncoder>(rgb),
                                                  std::make_unique<model::CnnImageEncoder>(depth));
    return x;
  }();
  return f;
}

// An untrained tiny policy over the fixture's 16 + 8 feature dimensions, in eval mode.
std::shared_ptr<model::Policy> untrained_policy(uint64_t seed) {
  auto o = model::preset_options("tiny");
  o.rgb_dim = 16;
  o.depth_dim = 8;
  torch::manual_seed(seed);
  auto policy = model::make_policy(o);
  policy->eval();
  return policy;
}

CollectConfig config() {
  CollectConfig c;
  c.scenes_dir = (fixture().root / "scene_datasets").string();
  c.batch = 2;
  c.commit_every = 2;
  c.progress = false;
  c.ego_map.size = 8;
  return c;
}

// A stage-2 starting point for DAgger: the expert's trajectories and one epoch of BC on them.
TrainConfig dagger_start(const std::string& name, const Simulator& sim) {
  const auto& f = fixture();
  std::string expert = (f.root / (name + "_base.lmdb")).string();
  collect_trajectories(f.episodes, sim, *f.encoders, expert, config());
  TrainConfig tc;
  tc.run_dir = (f.root / (name + "_init")).string();
  tc.stores = {expert};
  tc.stage = 2;
  tc.epochs = 1;
  tc.validate_every = 0;
  return tc;
}

// Two iterations of `episodes` rollouts and one epoch each, into <root>/<name>_rollouts.lmdb.
DaggerConfig dagger_config(const std::string& name, int episodes) {
  DaggerConfig dc;
  dc.iterations = 2;
  dc.episodes_per_iteration = episodes;
  dc.epochs = 1;
  dc.store = (fixture().root / (name + "_rollouts.lmdb")).string();
  return dc;
}

}  // namespace

TEST(Collector, RecordsTheExpertWithEveryTarget) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  std::string path = (f.root / "expert.lmdb").string();
  CollectSummary s = collect_trajectories(f.episodes, sim, *f.encoders, path, config());
  EXPECT_EQ(s.collected, 3);
  EXPECT_EQ(s.skipped, 0);
  ASSERT_TRUE(s.metrics.success.has_value());
  EXPECT_DOUBLE_EQ(*s.metrics.success, 1.0);  // the expert reaches every goal

  auto store = TrajectoryStore::open_for_read(path);
  ASSERT_EQ(store.size(), 3u);
  EXPECT_EQ(store.schema().views, 4);
  EXPECT_EQ(store.schema().rgb_dim, 16);
  int64_t steps = 0;
  for (const auto& key : store.keys()) {
    TrajectoryRecord r = store.get(key);
    steps += r.steps;
    EXPECT_GT(r.steps, 5);
    EXPECT_EQ(r.expert_action, r.taken_action);  // pure expert
    EXPECT_EQ(r.expert_action.back(), 0);        // ends with STOP
    EXPECT_EQ(r.prev_action.front(), -1);
    for (int t = 1; t < r.steps; ++t) EXPECT_EQ(r.prev_action[static_cast<size_t>(t)], r.taken_action[static_cast<size_t>(t - 1)]);
    EXPECT_FLOAT_EQ(r.progress.front(), 1.0f);
    EXPECT_LT(r.progress.back(), 0.2f);
    // The map at the last step has seen free floor; walls come within its 1.6 m on the way.
    auto last = r.ego_map.end() - 64;
    EXPECT_GT(std::count(last, r.ego_map.end(), 0), 0);
    EXPECT_GT(std::count(r.ego_map.begin(), r.ego_map.end(), 1), 0);
    // Some view sees a wall (category 1 at index 0).
    bool wall = false;
    for (size_t i = 0; i < r.vsp_presence.size(); i += 40) wall |= r.vsp_presence[i] == 1;
    EXPECT_TRUE(wall);
    EXPECT_EQ(r.components.size(), r.instruction.size());
    EXPECT_FLOAT_EQ(r.pose[0], 0.0f);  // start-relative
    EXPECT_FLOAT_EQ(r.pose[3], 1.0f);
  }
  EXPECT_EQ(steps, s.steps);

  // Collecting again skips everything: nothing duplicated.
  CollectSummary again = collect_trajectories(f.episodes, sim, *f.encoders, path, config());
  EXPECT_EQ(again.skipped, 3);
  EXPECT_EQ(again.collected, 0);
  EXPECT_EQ(TrajectoryStore::open_for_read(path).size(), 3u);

  // The records make a valid training batch.
  std::vector<TrajectoryRecord> recs;
  for (const auto& key : store.keys()) recs.push_back(store.get(key));
  auto batch = make_trajectory_batch({&recs[0], &recs[1], &recs[2]});
  model::validate_batch(batch, 16, 8, true);
}

TEST(Collector, DaggerMixtureRecordsExpertLabelsFromTheAgentsState) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  auto policy = untrained_policy(1);
  CollectConfig c = config();
  c.expert_probability = 0.3;
  c.key_prefix = "dagger1/";
  std::string path = (f.root / "dagger.lmdb").string();
  // A gold alignment of the expert's steps, which a mixed rollout must not inherit.
  std::vector<EvalEpisode> eps = f.episodes;
  for (auto& e : eps) e.sub_instructions = {SubInstruction{0, 5, 0, 3}};
  CollectSummary s = collect_trajectories(eps, sim, *f.encoders, path, c, policy);
  EXPECT_EQ(s.collected, 3);
  auto store = TrajectoryStore::open_for_read(path);
  int differ = 0;
  for (const auto& key : store.keys()) {
    EXPECT_EQ(key.rfind("dagger1/", 0), 0u);
    TrajectoryRecord r = store.get(key);
    for (int t = 0; t < r.steps; ++t) differ += r.expert_action[static_cast<size_t>(t)] != r.taken_action[static_cast<size_t>(t)];
    EXPECT_TRUE(r.sub_instructions.empty());
  }
  EXPECT_GT(differ, 0);  // an untrained policy disagrees with the expert
}

TEST(Collector, PolicyEvaluationRunsInWaves) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  auto o = model::preset_options("tiny");
  o.rgb_dim = 16;
  o.depth_dim = 8;
  auto policy = model::make_policy(o);
  PolicyEvalConfig pc;
  pc.scenes_dir = (f.root / "scene_datasets").string();
  pc.batch_size = 2;
  pc.progress = false;
  EvalResult a = evaluate_policy(policy, *f.encoders, f.episodes, sim, pc);
  ASSERT_EQ(a.episodes.size(), 3u);
  for (const auto& e : a.episodes) EXPECT_FALSE(e.failed());
  // Deterministic: the same policy gives the same paths.
  EvalResult b = evaluate_policy(policy, *f.encoders, f.episodes, sim, pc);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(a.episodes[i].steps_taken, b.episodes[i].steps_taken);
}

TEST(Collector, PolicyEvaluationRecordsTheWordWeightsOfEveryStep) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  auto policy = untrained_policy(3);
  PolicyEvalConfig pc;
  pc.scenes_dir = (f.root / "scene_datasets").string();
  pc.batch_size = 2;
  pc.progress = false;
  pc.max_episodes = 2;
  pc.record_steps = true;
  EvalResult r = evaluate_policy(policy, *f.encoders, f.episodes, sim, pc);
  const size_t words = std::min<size_t>(unpadded_tokens(f.episodes[0].instruction_tokens).size(),
                                        static_cast<size_t>(policy->options().max_instruction_len));
  ASSERT_EQ(r.steps.size(), 2u);
  for (const auto& [id, steps] : r.steps) {
    ASSERT_FALSE(steps.empty()) << id;
    for (const auto& s : steps) {
      ASSERT_TRUE(s.details.contains("word_weights")) << id;
      const auto w = s.details["word_weights"].get<std::vector<float>>();
      ASSERT_EQ(w.size(), words) << id;
      for (float x : w) {
        EXPECT_GE(x, 0.0f);
        EXPECT_LE(x, 1.0f);
      }
    }
  }
  // Without step records the agent copies no weights off the policy at all (they would only be dropped).
  {
    RolloutOptions ro;
    ro.expert_probability = 0;
    ro.batch = 2;
    RolloutAgent agent(sim, *f.encoders, policy, ro);
    PolicyEvalConfig quiet = pc;
    quiet.record_steps = false;
    evaluate(agent, f.episodes, sim, quiet);
    EXPECT_TRUE(agent.step_details(0).empty());
    evaluate(agent, f.episodes, sim, pc);
    EXPECT_TRUE(agent.step_details(0).contains("word_weights")) << "kept again once steps are recorded";
  }
  // A policy without a progress tracker reports none.
  auto o = model::preset_options("tiny");
  o.rgb_dim = 16;
  o.depth_dim = 8;
  o.type = "seq2seq";
  auto plain = model::make_policy(o);
  plain->eval();
  EvalResult s = evaluate_policy(plain, *f.encoders, f.episodes, sim, pc);
  for (const auto& [id, steps] : s.steps)
    for (const auto& st : steps) EXPECT_FALSE(st.details.contains("word_weights")) << id;
}

// The viewer's ego maps (issue 25): with step records, every step of an ISR policy carries the true map —
// exactly what an EgoMapBuilder makes from the panoramas at the poses the agent acted from — and the map
// head's argmax at the head's size and classes; without step records, or for a policy without a map head,
// none.
TEST(Collector, PolicyEvaluationRecordsTheTrueAndPredictedEgoMapsOfEveryStep) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  auto policy = untrained_policy(3);
  const int S = policy->options().map_size, C = policy->options().map_classes;
  PolicyEvalConfig pc;
  pc.scenes_dir = (f.root / "scene_datasets").string();
  pc.batch_size = 2;
  pc.progress = false;
  pc.max_episodes = 2;
  pc.record_steps = true;
  EvalResult r = evaluate_policy(policy, *f.encoders, f.episodes, sim, pc);
  ASSERT_EQ(r.steps.size(), 2u);
  SceneCache cache(pc.scenes_dir, f.sim_cfg);
  size_t changed = 0, compared = 0;
  for (const auto& [id, steps] : r.steps) {
    const EvalEpisode& ep = *std::find_if(f.episodes.begin(), f.episodes.end(), [&](const EvalEpisode& e) { return e.episode_id == id; });
    auto scene = cache.get(ep.scene_id);
    AgentState st = sim.reset(*scene, ep.start_position, ep.start_heading, "episode " + id);
    EgoMapBuilder builder(EgoMapSpec{S});
    Observation obs;
    std::vector<int> previous;
    for (size_t t = 0; t < steps.size(); ++t) {
      const Json& d = steps[t].details;
      ASSERT_TRUE(d.contains("ego_map")) << id << " step " << t;
      const Json& m = d["ego_map"];
      ASSERT_EQ(m["size"], S);
      const auto truth = m["true"].get<std::vector<int>>(), predicted = m["predicted"].get<std::vector<int>>();
      ASSERT_EQ(truth.size(), static_cast<size_t>(S * S));
      ASSERT_EQ(predicted.size(), static_cast<size_t>(S * S));
      for (int v : truth) ASSERT_TRUE(v >= -1 && v <= 40) << v;
      for (int v : predicted) ASSERT_TRUE(v >= 0 && v < C) << v;
      // The agent acted at step t from the pose the previous record left it in (the start at t = 0).
      if (t > 0) {
        st.position = steps[t - 1].position;
        st.heading = steps[t - 1].heading;
      }
      sim.observe(st, obs);
      builder.observe(obs.panorama, st.position, f.sim_cfg.camera);
      const EgoMap expected = builder.map(st.position, st.heading);
      EXPECT_EQ(truth, std::vector<int>(expected.cells.begin(), expected.cells.end())) << id << " step " << t;
      ++compared;
      if (!previous.empty() && previous != truth) ++changed;
      previous = truth;
    }
  }
  EXPECT_GT(compared, 2u);
  EXPECT_GT(changed, 0u) << "the true map never changed along the episodes";
  // Without step records the agent decodes and projects nothing.
  {
    RolloutOptions ro;
    ro.batch = 2;
    RolloutAgent agent(sim, *f.encoders, policy, ro);
    PolicyEvalConfig quiet = pc;
    quiet.record_steps = false;
    evaluate(agent, f.episodes, sim, quiet);
    EXPECT_FALSE(agent.step_details(0).contains("ego_map"));
  }
  EvalResult quiet = evaluate_policy(policy, *f.encoders, f.episodes, sim, [&] { auto c = pc; c.record_steps = false; return c; }());
  EXPECT_TRUE(quiet.steps.empty());
  // Seq2Seq has no map head: its steps carry none (the page then leaves the maps out).
  auto o = model::preset_options("tiny");
  o.rgb_dim = 16;
  o.depth_dim = 8;
  o.type = "seq2seq";
  auto plain = model::make_policy(o);
  plain->eval();
  EvalResult s = evaluate_policy(plain, *f.encoders, f.episodes, sim, pc);
  ASSERT_FALSE(s.steps.empty());
  for (const auto& [id, steps] : s.steps)
    for (const auto& st : steps) EXPECT_FALSE(st.details.contains("ego_map")) << id;
  // Nor does an ISR policy whose map head L_Map does not train.
  auto no_map = model::preset_options("tiny");
  no_map.rgb_dim = 16;
  no_map.depth_dim = 8;
  no_map.loss.map = false;
  torch::manual_seed(3);
  auto untrained_head = model::make_policy(no_map);
  untrained_head->eval();
  EvalResult u = evaluate_policy(untrained_head, *f.encoders, f.episodes, sim, pc);
  for (const auto& [id, steps] : u.steps)
    for (const auto& st : steps) EXPECT_FALSE(st.details.contains("ego_map")) << id;
}

// The waypoint space: each decision of an ISR policy carries its true and predicted ego maps (the true one
// from the decision panoramas, as its L_Map target), the steps that execute a waypoint none. The shipped
// encoders and predictor propose the candidates (12 views, as the predictor reads).
TEST(Collector, WaypointPolicyEvaluationRecordsTheEgoMapsOfEachDecision) {
  const auto& f = fixture();
  // RVINAV_DEFAULT_SHARED is "<checkout>/../shared": the checkout's models/ folder is beside its sources.
  const fs::path models = fs::path(RVINAV_DEFAULT_SHARED).parent_path().parent_path() / "models";
  const FrozenEncoders enc = FrozenEncoders::load((models / "encoders-v1.pt").string());
  SimConfig cfg;
  cfg.num_views = 12;
  Simulator sim(cfg);
  auto o = model::preset_options("tiny");
  o.rgb_dim = enc.rgb_dim();
  o.depth_dim = enc.depth_dim();
  o.action_space = "waypoint";
  torch::manual_seed(5);
  auto policy = model::make_policy(o);
  PolicyEvalConfig pc;
  pc.scenes_dir = (f.root / "scene_datasets").string();
  pc.batch_size = 2;
  pc.progress = false;
  pc.max_episodes = 2;
  pc.record_steps = true;
  pc.predictor = (models / "cwp-v1.pt").string();
  EvalResult r = evaluate_policy(policy, enc, f.episodes, sim, pc);
  size_t decisions = 0, observed = 0;
  for (const auto& [id, steps] : r.steps)
    for (const auto& s : steps) {
      if (!s.details.contains("decision")) {
        EXPECT_FALSE(s.details.contains("ego_map")) << id;
        continue;
      }
      ASSERT_TRUE(s.details.contains("ego_map")) << id;
      const Json& m = s.details["ego_map"];
      ASSERT_EQ(m["size"], o.map_size);
      const auto truth = m["true"].get<std::vector<int>>(), predicted = m["predicted"].get<std::vector<int>>();
      ASSERT_EQ(truth.size(), static_cast<size_t>(o.map_size * o.map_size));
      ASSERT_EQ(predicted.size(), truth.size());
      for (int v : truth) EXPECT_TRUE(v >= -1 && v <= 40) << v;
      for (int v : predicted) EXPECT_TRUE(v >= 0 && v < o.map_classes) << v;
      // An 8 × 8 map (1.6 m) may hold nothing at the first decision (the floor in view starts further
      // out); what the decision panoramas showed comes into it as the agent moves.
      observed += std::any_of(truth.begin(), truth.end(), [](int v) { return v >= 0; });
      ++decisions;
    }
  EXPECT_GE(decisions, 2u);
  EXPECT_GT(observed, 0u) << decisions << " decisions";
}

TEST(CheckpointAgent, DecidesLikeThePolicyItLoadedAndRefusesOtherEncoders) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  auto policy = untrained_policy(4);
  const fs::path dir = f.root / "ckpt_agent";
  fs::create_directories(dir);
  const std::string enc = (dir / "encoders.pt").string(), ckpt = (dir / "run" / "ckpt.1.pt").string();
  f.encoders->save(enc);
  model::TrainCounters counters;
  counters.extra["encoders_fingerprint"] = f.encoders->weights_fingerprint();
  model::save_checkpoint(ckpt, *policy, nullptr, counters);
  PolicyEvalConfig pc;
  pc.scenes_dir = (f.root / "scene_datasets").string();
  pc.batch_size = 2;
  pc.progress = false;
  EvalResult direct = evaluate_policy(policy, *f.encoders, f.episodes, sim, pc);
  auto agent = make_checkpoint_agent(ckpt, enc, sim, 2, "", "");
  EXPECT_EQ(agent->name(), "run");  // the run folder names the agent
  EvalResult loaded = evaluate(*agent, f.episodes, sim, pc);
  ASSERT_EQ(loaded.episodes.size(), direct.episodes.size());
  for (size_t i = 0; i < direct.episodes.size(); ++i) {
    EXPECT_EQ(loaded.episodes[i].steps_taken, direct.episodes[i].steps_taken) << i;
    EXPECT_EQ(loaded.episodes[i].distance_to_goal, direct.episodes[i].distance_to_goal) << i;
  }
  // Encoders of the same sizes but other weights: refused, naming the fingerprints.
  torch::manual_seed(9);
  FrozenEncoders other(std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{3, 16, 8}),
                       std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{1, 8, 8}));
  const std::string other_file = (dir / "other.pt").string();
  other.save(other_file);
  try {
    make_checkpoint_agent(ckpt, other_file, sim, 2, "", "");
    ADD_FAILURE() << "other encoders were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fingerprint"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(f.encoders->weights_fingerprint()), std::string::npos) << e.what();
  }
  // A missing checkpoint is an error too.
  EXPECT_THROW(make_checkpoint_agent((dir / "missing.pt").string(), enc, sim, 2, "", ""), Error);
}

TEST(Collector, LabelSources) {
  EvalEpisode e = fixture().episodes[0];
  auto parsed = instruction_components(e, "parser");
  auto other = instruction_components(e, "other");
  ASSERT_EQ(parsed.size(), other.size());
  EXPECT_GT(std::count(parsed.begin(), parsed.end(), static_cast<uint8_t>(Component::kScene)), 0);  // bedroom
  EXPECT_EQ(std::count(other.begin(), other.end(), static_cast<uint8_t>(Component::kOther)),
            static_cast<long>(other.size()));
  e.component_labels.assign(3, Component::kLandmark);  // wrong count
  EXPECT_THROW(instruction_components(e, "gold"), Error);
  EXPECT_THROW(instruction_components(e, "nonsense"), Error);
}

TEST(Dagger, IterationsRollOutAggregateRetrainAndResume) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  TrainConfig tc = dagger_start("dagger", sim);
  TrainResult init = train_bc(tc, model::preset_options("tiny"));

  DaggerConfig dc = dagger_config("dagger", 2);
  TrainConfig base = tc;
  base.run_dir = (f.root / "dagger_run").string();
  DaggerResult r = run_dagger(dc, base, init.last_checkpoint, f.episodes, sim, *f.encoders, config());
  ASSERT_EQ(r.iterations.size(), 2u);
  EXPECT_TRUE(fs::exists(r.final_checkpoint));
  EXPECT_TRUE(fs::exists(fs::path(base.run_dir) / "iter2" / "done.json"));
  auto store = TrajectoryStore::open_for_read(dc.store);
  EXPECT_EQ(store.size(), 4u);  // 2 rollouts per iteration, keys dagger1/… and dagger2/…
  EXPECT_EQ(store.keys().front().rfind("dagger1/", 0), 0u);
  EXPECT_EQ(store.keys().back().rfind("dagger2/", 0), 0u);
  auto ck = model::load_checkpoint(r.final_checkpoint);
  EXPECT_EQ(ck.counters.dagger_iteration, 2);
  EXPECT_EQ(ck.options.loss.stage, 2);
  EXPECT_DOUBLE_EQ(ck.options.lr, 5e-5);
  // A rerun finds both iterations done and changes nothing.
  DaggerResult again = run_dagger(dc, base, init.last_checkpoint, f.episodes, sim, *f.encoders, config());
  EXPECT_TRUE(again.iterations.empty());
  EXPECT_EQ(again.final_checkpoint, r.final_checkpoint);
}

// Two ranks (threads of this process, each with its own process group): each rolls out its share of the
// episodes into its own store, they train together, validation is split and gathered.
TEST(Dagger, TwoRanksShareRolloutsTrainTogetherAndGatherValidation) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  TrainConfig tc = dagger_start("dist", sim);
  TrainResult init = train_bc(tc, model::preset_options("tiny"));

  DaggerConfig dc = dagger_config("dist", 3);
  TrainConfig base = tc;
  base.run_dir = (f.root / "dist_run").string();
  base.batch = 2;  // one trajectory per rank and update
  base.validate_every = 1;
  std::vector<Json> validations(2);
  std::vector<std::string> finals(2);
  auto errors = test::run_two_ranks([&](Communicator& comm) {
    PolicyEvalConfig pc;
    pc.scenes_dir = config().scenes_dir;
    pc.progress = false;
    Validator v = make_validator(f.episodes, sim, *f.encoders, pc, "val", &comm);
    DaggerResult res = run_dagger(dc, base, init.last_checkpoint, f.episodes, sim, *f.encoders, config(), v, &comm);
    validations[static_cast<size_t>(comm.rank())] = res.iterations.back().last_validation;
    finals[static_cast<size_t>(comm.rank())] = res.final_checkpoint;
  });
  ASSERT_EQ(errors[0], "");
  ASSERT_EQ(errors[1], "");
  // Episodes 0 and 2 of each iteration on rank 0, episode 1 on rank 1, each in its own store.
  EXPECT_EQ(TrajectoryStore::open_for_read(rank_store_path(dc.store, 0, 2)).size(), 4u);
  EXPECT_EQ(TrajectoryStore::open_for_read(rank_store_path(dc.store, 1, 2)).size(), 2u);
  EXPECT_FALSE(fs::exists(dc.store));
  // Validation covers all three episodes on both ranks, with the same numbers.
  EXPECT_EQ(validations[0].value("episodes", 0), 3);
  for (auto& v : validations) v.erase("seconds");  // each rank's own wall time
  EXPECT_EQ(validations[0], validations[1]);
  EXPECT_EQ(finals[0], finals[1]);
  ASSERT_TRUE(fs::exists(finals[0]));
  Json done = read_json((fs::path(base.run_dir) / "iter2" / "done.json").string());
  EXPECT_EQ(done.value("world_size", 0), 2);
  EXPECT_EQ(model::load_checkpoint(finals[0]).counters.dagger_iteration, 2);
}

TEST(Collector, ObjectNavEpisodesWithOneForwardView) {
  const auto& f = fixture();
  SimConfig cfg = task_sim_config(TaskKind::kObjectNav, f.sim_cfg);
  ASSERT_EQ(cfg.num_views, 1);
  Simulator sim(cfg);
  EvalEpisode e = f.episodes[0];
  e.task = TaskKind::kObjectNav;
  e.episode_id = "on1";
  e.instruction_text = objectnav_instruction("counter");
  e.instruction_tokens = objectnav_vocab().encode(e.instruction_text, 200);
  e.goals = {test::at(7.2, 1.5), test::at(7.2, 2.0), test::at(7.2, 2.5)};  // view points by the counter
  e.success_distance = kObjectNavSuccessDistance;
  std::string path = (f.root / "objectnav.lmdb").string();
  CollectSummary s = collect_trajectories({e}, sim, *f.encoders, path, config());
  ASSERT_EQ(s.collected, 1);
  EXPECT_DOUBLE_EQ(s.metrics.success.value_or(0), 1.0);
  auto store = TrajectoryStore::open_for_read(path);
  EXPECT_EQ(store.schema().views, 1);
  EXPECT_EQ(store.schema().task, static_cast<int>(TaskKind::kObjectNav));
  TrajectoryRecord r = store.get("on1");
  EXPECT_EQ(r.views, 1);
  EXPECT_EQ(r.instruction.size(), r.components.size());
  // The policy trains on it and evaluates with one view.
  TrainConfig tc;
  tc.run_dir = (f.root / "objectnav_run").string();
  tc.stores = {path};
  tc.epochs = 1;
  tc.validate_every = 0;
  TrainResult tr = train_bc(tc, model::preset_options("tiny"));
  EXPECT_EQ(tr.updates, 1);
  PolicyEvalConfig pc;
  pc.scenes_dir = (f.root / "scene_datasets").string();
  pc.progress = false;
  EvalResult er = evaluate_policy(model::load_checkpoint(tr.last_checkpoint).policy, *f.encoders, {e}, sim, pc);
  ASSERT_EQ(er.episodes.size(), 1u);
  EXPECT_TRUE(er.episodes[0].distance_to_success.has_value());
}

TEST(Collector, SearchExpertDemonstratesAndLabelsObjectNavEpisodes) {
  // An episode to the counter's view points demonstrated by the searching expert, with a goal category the
  // scene has none of (mpcat40 18, toilet) so that it never sees it and has to sweep both rooms: it reaches
  // the goal too, takes more steps than the shortest-path follower, says so in the store's header, and labels
  // a DAgger mixture from the agent's own states.
  const auto& f = fixture();
  SimConfig cfg = task_sim_config(TaskKind::kObjectNav, f.sim_cfg);
  Simulator sim(cfg);
  EvalEpisode e = f.episodes[0];
  e.task = TaskKind::kObjectNav;
  e.episode_id = "search1";
  e.goal_category = 18;
  e.instruction_text = objectnav_instruction("counter");
  e.instruction_tokens = objectnav_vocab().encode(e.instruction_text, 200);
  e.goals = {test::at(7.2, 1.5), test::at(7.2, 2.0), test::at(7.2, 2.5)};
  e.success_distance = kObjectNavSuccessDistance;
  CollectConfig c = config();
  CollectSummary shortest = collect_trajectories({e}, sim, *f.encoders, (f.root / "on_shortest.lmdb").string(), c);
  c.expert = "search";
  std::string path = (f.root / "on_search.lmdb").string();
  CollectSummary s = collect_trajectories({e}, sim, *f.encoders, path, c);
  ASSERT_EQ(s.collected, 1);
  EXPECT_DOUBLE_EQ(s.metrics.success.value_or(0), 1.0);
  EXPECT_GT(s.steps, shortest.steps);
  {
    auto store = TrajectoryStore::open_for_read(path);
    EXPECT_EQ(store.producer().at("collect").at("expert"), "search");
    TrajectoryRecord r = store.get("search1");
    EXPECT_EQ(r.expert_action, r.taken_action);
    EXPECT_EQ(r.expert_action.back(), 0);
  }

  auto policy = untrained_policy(2);
  c.expert_probability = 0.5;
  c.key_prefix = "dagger1/";
  CollectSummary mixed = collect_trajectories({e}, sim, *f.encoders, path, c, policy);
  ASSERT_EQ(mixed.collected, 1);
  TrajectoryRecord r = TrajectoryStore::open_for_read(path).get("dagger1/search1");
  for (int8_t a : r.expert_action) EXPECT_TRUE(a >= 0 && a <= 3);

  c.expert = "oracle";
  EXPECT_THROW(collect_trajectories({e}, sim, *f.encoders, (f.root / "on_bad.lmdb").string(), c, policy), Error);
}

// Issue 23 item 9: episode ids repeat across splits; a store holding train episodes said "3 of 3 already
// there" for val_unseen and added nothing. Keys now carry the split.
TEST(Collector, StoreKeysCarryTheSplit) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  const std::string path = (f.root / "splits.lmdb").string();
  CollectSummary a = collect_trajectories(f.episodes, sim, *f.encoders, path, config(), nullptr, Json{{"split", "train"}});
  EXPECT_EQ(a.collected, 3);
  CollectSummary b = collect_trajectories(f.episodes, sim, *f.encoders, path, config(), nullptr, Json{{"split", "val_unseen"}});
  EXPECT_EQ(b.skipped, 0);
  EXPECT_EQ(b.collected, 3);
  auto store = TrajectoryStore::open_for_read(path);
  EXPECT_EQ(store.keys(), (std::vector<std::string>{"train/1", "train/2", "train/3", "val_unseen/1", "val_unseen/2",
                                                     "val_unseen/3"}));
}

// Stores written before split keys (no "key_format" in the header) keep their bare ids for the split
// they hold and refuse another.
TEST(Collector, StoresWithBareIdsKeepTheirSplit) {
  const auto& f = fixture();
  Simulator sim(f.sim_cfg);
  const std::string path = (f.root / "legacy.lmdb").string();
  StoreSchema schema;
  schema.task = 0;
  schema.views = f.sim_cfg.num_views;
  schema.rgb_dim = static_cast<int>(f.encoders->rgb_dim());
  schema.depth_dim = static_cast<int>(f.encoders->depth_dim());
  schema.map_size = config().ego_map.size;
  schema.vsp_categories = kVspCategories;
  { TrajectoryStore::open_for_write(path, schema, Json{{"split", "train"}}); }
  CollectSummary a = collect_trajectories(f.episodes, sim, *f.encoders, path, config(), nullptr, Json{{"split", "train"}});
  EXPECT_EQ(a.collected, 3);
  EXPECT_EQ(TrajectoryStore::open_for_read(path).keys(), (std::vector<std::string>{"1", "2", "3"}));
  try {
    collect_trajectories(f.episodes, sim, *f.encoders, path, config(), nullptr, Json{{"split", "val_unseen"}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("split: this store holds train episodes under bare episode ids"), std::string::npos)
        << e.what();
  }
}
