#pragma once
// The TorchScript source that LibTorch's serialize::OutputArchive writes into a checkpoint or an encoder
// file (<archive>/code/**.py), checked against the shape rvinav's writers give it before LibTorch parses it.
//
// Why: LibTorch compiles that source when it opens an archive, and its parser is not hardened against
// hostile text — a crafted file whose CRCs match crashed it (SEGV in ScriptTypeParser::parseClassConstant,
// found by fuzz/encoders_fuzz.cpp), which no catch can turn into an error. rvinav's writers only ever emit
// one class per file holding attribute declarations, so anything else is refused here first.
#include <cstddef>
#include <string>

namespace rvinav {

// Longer source is refused (a checkpoint's largest declaration is a few KiB).
constexpr std::size_t kTorchArchiveCodeMaxBytes = 1 << 20;

// Empty when `text` has the shape of an OutputArchive module declaration:
//   class Module(Module):
//     __parameters__ = ["name", ...]
//     __buffers__ = ["name", ...]
//   followed by lines `  ident : Type`, `  __annotations__ = []` or `  __annotations__["key"] = Type`,
// each ending in a newline, where Type is Tensor, int, float, bool, str, Tuple[...] / List[...] of those,
// or __torch__[.___torch_mangle_N].Module. Otherwise the reason, naming the line ("line 4: ...").
std::string torch_archive_code_problem(const std::string& text);

}  // namespace rvinav
