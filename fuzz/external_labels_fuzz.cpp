// ExternalLabels::load on arbitrary bytes written to a .json file, then find() of the episode ids "1".."3".
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "fuzz_support.h"
#include "lang/external_labels.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rvinav::fuzz::write_input(data, size, "labels.json");
  try {
    const rvinav::ExternalLabels labels = rvinav::ExternalLabels::load(path);
    for (const char* id : {"1", "2", "3"}) (void)labels.find(id, size % 32);
  } catch (const rvinav::Error&) {
  }
  return 0;
}
