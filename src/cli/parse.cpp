// `rvinav parse`: decouples one instruction into components (landmark, scene, action, orientation,
// other), or a whole R2R-format file with --file and prints the corpus summary.
#include <unistd.h>

#include <cstdio>

#include "cli/command_registry.h"
#include "core/error.h"
#include "lang/corpus_report.h"
#include "lang/decoupler.h"

namespace {

struct ParseArgs {
  std::string text;
  std::vector<std::string> files;
  bool json = false;
  bool no_parser = false;
};

void run(const ParseArgs& a) {
  using namespace rvinav;
  DecouplerOptions opts;
  opts.use_parser = !a.no_parser;
  Decoupler decoupler(opts);
  if (a.files.empty()) {
    if (a.text.empty()) fail("", "parse", "text", "give an instruction or --file");
    const Decoupled d = decoupler.decouple(a.text);
    if (a.json) {
      std::printf("%s\n", decoupled_to_json(d).dump().c_str());
    } else {
      std::printf("%s\n", format_decoupled(d, isatty(STDOUT_FILENO) != 0).c_str());
      std::printf("sentences %d, linked completely %d\n", d.sentences, d.sentences_linked);
    }
    return;
  }
  std::vector<std::string> instructions;
  for (const auto& f : a.files) {
    auto v = read_r2r_instructions(f);
    instructions.insert(instructions.end(), v.begin(), v.end());
  }
  decoupler.decouple("Walk forward.");  // opens the dictionary outside the timed loop
  const CorpusReport r = decouple_corpus(instructions, decoupler);
  if (a.json) {
    std::printf("%s\n", r.to_json().dump(2).c_str());
    return;
  }
  std::printf("instructions %lld, tokens %lld, sentences %lld\n", static_cast<long long>(r.instructions),
              static_cast<long long>(r.tokens), static_cast<long long>(r.sentences));
  for (int c = 0; c < kNumComponents; ++c)
    std::printf("  %-12s %6.2f%%\n", std::string(component_name(static_cast<Component>(c))).c_str(),
                100.0 * r.share(static_cast<Component>(c)));
  std::printf("linked completely (no null links): %.2f%% of sentences\n", 100.0 * r.linked_share());
  std::printf("errors: %lld\n", static_cast<long long>(r.errors));
  for (const auto& m : r.error_messages) std::printf("  %s\n", m.c_str());
  std::printf("throughput: %.1f instructions/s of one core's CPU time (%.1f s CPU); %.1f instructions/s wall "
              "(%.1f s, machine shared)\n",
              r.per_cpu_second(), r.cpu_seconds, r.per_second(), r.seconds);
}

const rvinav::cli::CommandRegistrar reg(300, [](CLI::App& app) {
  auto args = std::make_shared<ParseArgs>();
  auto* cmd = app.add_subcommand("parse", "decouple instructions into landmark/scene/action/orientation/other");
  cmd->add_option("text", args->text, "an instruction");
  cmd->add_option("--file", args->files, "R2R-format JSON file(s): a list of {instructions: [...]}");
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->add_flag("--no-parser", args->no_parser, "lexicon and dictionary rules only (no link-grammar linkage)");
  cmd->callback([args] { run(*args); });
});

}  // namespace
