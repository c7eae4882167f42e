#pragma once
// Checks the CRC-32 that a zip file stores for each of its entries. LibTorch's archives (checkpoints,
// the frozen encoders) are zip files whose reader does not verify these, so a flipped bit in a tensor
// would otherwise load silently; Python's zipfile is what noticed.
#include <string>

namespace rvinav {

// Error "<path>: <entry>: crc: ..." at the first entry whose stored bytes do not match their CRC-32 or
// whose data lies outside the file, "<path>: zip: ..." when the central directory is unreadable (a
// truncated file). Entries stored compressed are checked after inflating.
void verify_zip_crcs(const std::string& path);

// verify_zip_crcs, and what LibTorch parses when it opens the archive must look as its writers make it
// (stored or deflated): every TorchScript source entry (*.py) the shape rvinav's OutputArchive writers give
// it (core/torch_archive_code.h; a crafted one crashed LibTorch's parser), every pickle (*.pkl,
// *.debug_pkl) the opcodes of LibTorch's Pickler with its lengths and memo ids in bounds
// (core/torch_archive_pickle.h; a crafted length made the Unpickler allocate gigabytes). Error "<path>:
// <entry>: TorchScript source not written by rvinav: line N: ..." / "...: pickle not written by LibTorch's
// Pickler: byte N: ...". For checkpoints and encoder files, before LibTorch reads them.
void verify_torch_archive(const std::string& path);

}  // namespace rvinav
