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

// verify_zip_crcs, and every TorchScript source entry (*.py; stored or deflated) must have the shape
// rvinav's OutputArchive writers give it (core/torch_archive_code.h): LibTorch parses that source when it
// opens the archive and a crafted one crashes its parser. Error "<path>: <entry>: TorchScript source not
// written by rvinav: line N: ...". For checkpoints and encoder files, before LibTorch reads them.
void verify_torch_archive(const std::string& path);

}  // namespace rvinav
