#pragma once
// Decoupling a whole R2R-format file (a JSON list of {instructions: [...]}) and summarising it: label
// distribution, share of sentences link-grammar linked completely, errors, throughput on one core.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/config.h"
#include "lang/component.h"
#include "lang/decoupler.h"

namespace rvinav {

struct CorpusReport {
  int64_t instructions = 0, tokens = 0, sentences = 0, sentences_linked = 0, errors = 0;
  std::array<int64_t, kNumComponents> counts{};  // tokens per Component
  double seconds = 0;                             // wall time of the decoupling (files read beforehand)
  double cpu_seconds = 0;                         // CPU time of the decoupling thread: one core's work
  std::vector<std::string> error_messages;        // the first few

  double share(Component c) const { return tokens ? double(counts[static_cast<int>(c)]) / tokens : 0.0; }
  double linked_share() const { return sentences ? double(sentences_linked) / sentences : 0.0; }
  double per_second() const { return seconds > 0 ? instructions / seconds : 0.0; }
  // Throughput per second of one core's CPU time: what one unshared core sustains, independent of
  // how many other processes share the machine.
  double per_cpu_second() const { return cpu_seconds > 0 ? instructions / cpu_seconds : 0.0; }
  Json to_json() const;
};

// Reads the instruction strings of R2R-format files; Error names the file and the record.
std::vector<std::string> read_r2r_instructions(const std::string& path);

// Decouples every instruction on the calling thread, with a Progress bar; an instruction that throws
// is counted in `errors` (and its message kept), never fatal.
CorpusReport decouple_corpus(const std::vector<std::string>& instructions, Decoupler& decoupler,
                             bool show_progress = true);

// "exit/action the/other ..." — coloured by component when `color` (ANSI).
std::string format_decoupled(const Decoupled& d, bool color);
Json decoupled_to_json(const Decoupled& d);

}  // namespace rvinav
