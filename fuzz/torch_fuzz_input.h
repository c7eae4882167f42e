#pragma once
// What the LibTorch-format harnesses (checkpoint, encoders) hand their reader: a file holding the input with
// every zip entry's CRC-32 rewritten (zip_crc_fixup.h), so that LibTorch's reader and rvinav's checks behind
// it are reached rather than the CRC check alone, and LibTorch on one thread (the fuzzer's timing and memory
// are per input, and the machine is shared).
#include <torch/torch.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "zip_crc_fixup.h"

namespace rvinav::fuzz {

inline std::string torch_input_file(const uint8_t* data, size_t size, const std::string& name) {
  static const bool one_thread = [] {
    torch::set_num_threads(1);
    return true;
  }();
  (void)one_thread;
  std::string bytes(reinterpret_cast<const char*>(data), size);
  fix_zip_crcs(bytes);
  return write_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), name);
}

}  // namespace rvinav::fuzz
