// load_vln_episodes on arbitrary bytes written to a json file.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_support.h"
#include "task/episode.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rvinav::fuzz::write_input(data, size, "episodes.json");
  try {
    (void)rvinav::load_vln_episodes(path);
  } catch (const rvinav::Error&) {
  }
  return 0;
}
