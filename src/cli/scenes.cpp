// `rvinav scenes generate --out DIR --count N --seed S [--first I]`: procedural houses (HouseGenerator).
// Other `scenes` sub-subcommands (scenes_stats.cpp) attach to the same `scenes` command through
// cli::find_or_add_subcommand; more can be added here as further add_* functions.
#include <cstdio>
#include <filesystem>

#include "cli/command_registry.h"
#include "core/config.h"
#include "core/json_io.h"
#include "scene/house_generator.h"
#include "scene/house_set.h"

namespace {

using namespace rvinav;

// Generator config: defaults, then --config (its "house" section), then --set house.<key>=<value>,
// then the explicit flags.
void add_generate(CLI::App* scenes) {
  struct Opts {
    std::string out = "data/scene_datasets/synth";
    int64_t count = 1;
    int64_t first = 0;
    uint64_t seed = 0;
    bool seed_given = false;
  };
  auto opts = std::make_shared<Opts>();
  auto* cmd = scenes->add_subcommand("generate", "generate procedural houses (.glb + .scene.json per scene)");
  rvinav::cli::reads_config(cmd, {"house"});
  cmd->add_option("--out", opts->out, "output folder (one sub-folder per scene)")->capture_default_str();
  cmd->add_option("--count", opts->count, "number of houses")->check(CLI::Range(int64_t{1}, int64_t{10000000}))->capture_default_str();
  cmd->add_option("--first", opts->first, "index of the first house (scene ids synth_<index>)")
      ->check(CLI::Range(int64_t{0}, int64_t{99999999}))
      ->capture_default_str();
  cmd->add_option_function<uint64_t>("--seed", [opts](const uint64_t& s) { opts->seed = s, opts->seed_given = true; },
                                     "dataset seed (house i uses Rng::derive(seed, \"house\", i))");
  cmd->footer("Generator settings: --set house.<key>=<value>, e.g. --set house.max_rooms=6 (keys: " +
              [] {
                std::string keys;
                const Json defaults = HouseGeneratorConfig{};
                for (const auto& [k, v] : defaults.items()) keys += (keys.empty() ? "" : ", ") + k;
                return keys;
              }() + ")");
  cmd->callback([opts] {
    const auto& g = cli::global_options();
    Config cfg(Json{{"house", Json(HouseGeneratorConfig{})}});
    if (!g.config_file.empty()) {
      Config file = Config::load(g.config_file);
      if (file.has("house")) cfg.merge(Json{{"house", file.at("house")}});
    }
    cfg.apply_overrides(g.overrides);
    auto house = cfg.get<HouseGeneratorConfig>("house", g.config_file.empty() ? "--set" : g.config_file);
    if (opts->seed_given) house.seed = opts->seed;
    house.validate("house");
    cfg.json()["house"] = house;
    const HouseGenerator gen(house);

    std::filesystem::create_directories(opts->out);
    Json resolved = cfg.json();
    resolved["generate"] = {{"out", opts->out}, {"count", opts->count}, {"first", opts->first}};
    write_json((std::filesystem::path(opts->out) / "scenes_generate.config.json").string(), resolved, 2);

    HouseSetSummary sum = generate_house_set(gen, opts->out, static_cast<uint64_t>(opts->first), opts->count);
    std::printf("wrote %lld scenes to %s (%.1f rooms, %.1f objects per scene)\n", static_cast<long long>(sum.scenes),
                opts->out.c_str(), sum.mean_rooms, sum.mean_objects);
  });
}

const rvinav::cli::CommandRegistrar reg(100, [](CLI::App& app) {
  auto* scenes = rvinav::cli::find_or_add_subcommand(app, "scenes", "generate and inspect procedural houses");
  scenes->require_subcommand(1);
  add_generate(scenes);
});

}  // namespace
