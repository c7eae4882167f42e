// Config::load + `--set key=value` overrides, then the sim and episodes sections the way the CLI reads them
// (cli_support.cpp sim_config_for, episodes.cpp): checked against the defaults, merged, converted,
// validated. Input: the config file's bytes, then after the first NUL byte one override per line.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "fuzz_support.h"
#include "sim/sim_config.h"
#include "synth/episode_generator.h"

namespace {

template <class T>
void read_section(const rvinav::Config& c, const char* section) {
  if (!c.has(section)) return;
  rvinav::Json merged = T{};
  rvinav::check_against_defaults(merged, c.at(section), std::string("config ") + section);
  merged.merge_patch(c.at(section));
  T value;
  try {
    value = merged.get<T>();
  } catch (const nlohmann::json::exception& e) {
    rvinav::fail(std::string("config ") + section, "", "", e.what());  // as the CLI does
  }
  value.validate(std::string("config ") + section);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t nul = input.find('\0');
  const std::string file = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::istringstream lines(input.substr(nul + 1));
    for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  }
  const std::string path = rvinav::fuzz::write_input(reinterpret_cast<const uint8_t*>(file.data()), file.size(),
                                                     "config.json");
  try {
    rvinav::Config c = rvinav::Config::load(path);
    c.apply_overrides(overrides);
    read_section<rvinav::SimConfig>(c, "sim");
    read_section<rvinav::EpisodeGeneratorConfig>(c, "episodes");
  } catch (const rvinav::Error&) {
  }
  return 0;
}
