// rvinav: one binary, one thin file per subcommand (see command_registry.h).
#include <csignal>
#include <cstdio>
#include <exception>

#include "cli/command_registry.h"
#include "cli/wait_policy.h"
#include "core/error.h"
#include "core/log.h"
#include "core/threads.h"

int main(int argc, char** argv) {
  using namespace rvinav;
  cli::ensure_passive_wait_policy(argv);
  // A peer that dies mid-write (a distributed rank, a closed pipe) must surface as an EPIPE error that the
  // collective turns into a one-line error and exit 2, not as SIGPIPE killing this process without a word
  // (Distributed.ADeadRankMakesTheOtherExitWithAnErrorInsteadOfHanging saw rank 0 die of signal 13 when its
  // write to the killed rank's socket came first).
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{"rvinav: vision-language navigation in continuous 3D indoor scenes, on a CPU"};
  app.require_subcommand(1);
  auto& g = cli::global_options();
  app.add_option("--threads", g.threads, "threads for LibTorch, OpenBLAS, Embree and the simulator")
      ->check(CLI::Range(1, 256))
      ->envname("RVINAV_THREADS");  // `rvinav launch` gives each local rank its share of the cores
  app.add_option("--log-level", g.log_level, "trace|debug|info|warn|error|off");
  app.add_option("--config", g.config_file, "JSON config file merged under the overrides");
  app.add_option("--set", g.overrides, "config override key=value (repeatable)");
  app.parse_complete_callback([&] {
    init_logging(g.log_level);
    set_num_threads(g.threads);
    cli::check_overrides_are_read(app, g.overrides);
  });
  cli::register_all(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
