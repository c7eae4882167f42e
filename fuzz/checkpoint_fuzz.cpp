// read_checkpoint_options and load_checkpoint (model/checkpoint.h) on arbitrary bytes written to a file (the
// API takes a path). Every zip entry's CRC-32 is checked before LibTorch reads the archive; the harness
// rewrites the CRCs (zip_crc_fixup.h) so that LibTorch's reader, the pickled records and rvinav's checks of
// the options and weights behind it are reached. LibTorch is Debian's build, not instrumented: ASan and
// UBSan watch rvinav's code and the harness; an exception LibTorch lets escape is a finding all the same.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "model/checkpoint.h"
#include "torch_fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rvinav::fuzz::torch_input_file(data, size, "ckpt.1.pt");
  try {
    (void)rvinav::model::read_checkpoint_options(path);
  } catch (const rvinav::Error&) {
  }
  try {
    rvinav::model::LoadedCheckpoint c = rvinav::model::load_checkpoint(path);
    (void)c.policy->options();
  } catch (const rvinav::Error&) {
  }
  return 0;
}
