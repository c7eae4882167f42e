#pragma once
// The pickles inside a checkpoint or an encoder file (<archive>/data.pkl, constants.pkl, code/**.debug_pkl),
// checked opcode by opcode before LibTorch's Unpickler runs them.
//
// Why: the Unpickler trusts every length and index it reads. A string whose length field says 2 GiB made
// it allocate and clear that much before noticing the entry was short (a > 10 s input of
// fuzz/encoders_fuzz.cpp), and a memo index reserves room for twice its value. rvinav's files are written
// by LibTorch's own Pickler (protocol 2), which uses a small set of opcodes with sequential memo ids, so
// anything else is refused here first.
#include <cstddef>
#include <string>

namespace rvinav {

// Longer pickles are refused (a checkpoint's data.pkl is a few hundred KiB).
constexpr std::size_t kTorchArchivePickleMaxBytes = 64u << 20;

// Empty when `bytes` is a protocol-2 pickle of the opcodes LibTorch's Pickler emits, every length and
// memo index within the pickle, ending at its one STOP. Otherwise the reason, naming the byte offset.
std::string torch_archive_pickle_problem(const std::string& bytes);

}  // namespace rvinav
