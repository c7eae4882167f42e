#pragma once
// The pickles inside a checkpoint or an encoder file (<archive>/data.pkl, constants.pkl, code/**.debug_pkl),
// checked opcode by opcode before LibTorch's Unpickler runs them.
//
// Why: the Unpickler trusts every length, index and size it reads. A string whose length field said 2 GiB
// made it allocate and clear that much before noticing the entry was short (a > 10 s input of
// fuzz/encoders_fuzz.cpp); a memo index reserves room for twice its value; and a tensor's storage is
// given the byte size its persistent id claims (numel × element size) over whatever record its key names,
// so a key changed to a smaller record let every read of the weight run past the end of that record (a
// heap overflow found by the same harness). rvinav's files are written by LibTorch's own Pickler
// (protocol 2), which uses a small set of opcodes with sequential memo ids, so anything else is refused
// here, and every storage reference is returned for the caller to hold against its record.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rvinav {

// Longer pickles are refused (a checkpoint's data.pkl is a few hundred KiB).
constexpr std::size_t kTorchArchivePickleMaxBytes = 64u << 20;

// A tensor storage the pickle refers to: LibTorch's persistent id ("storage", torch.<Type>Storage, key,
// location, numel), which makes it read the record "<archive>/data/<key>" as numel × element_bytes bytes.
struct TorchStorageRef {
  std::string key;
  uint64_t numel = 0;
  int element_bytes = 0;
};

// Empty when `bytes` is a protocol-2 pickle of the opcodes LibTorch's Pickler emits, every length and
// memo index within the pickle, its stack never underflowing, every persistent id a storage reference of a
// known type, ending at its one STOP; `storages` (when given) receives the storage references. Otherwise
// the reason, naming the byte offset.
std::string torch_archive_pickle_problem(const std::string& bytes, std::vector<TorchStorageRef>* storages = nullptr);

}  // namespace rvinav
