// FrozenEncoders::load (train/frozen_encoders.h) on arbitrary bytes written to a file (the API takes a
// path). Every zip entry's CRC-32 is checked before LibTorch reads the archive; the harness rewrites the
// CRCs (zip_crc_fixup.h) so that LibTorch's reader, the records and the options behind it are reached (a
// mutated tensor is still refused at the per-tensor checksum in `meta`). LibTorch is Debian's build, not
// instrumented: ASan and UBSan watch rvinav's code and the harness; an exception LibTorch lets escape is a
// finding all the same.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "train/frozen_encoders.h"
#include "torch_fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rvinav::fuzz::torch_input_file(data, size, "encoders.pt");
  try {
    rvinav::FrozenEncoders e = rvinav::FrozenEncoders::load(path);
    (void)e.weights_fingerprint();
  } catch (const rvinav::Error&) {
  }
  return 0;
}
