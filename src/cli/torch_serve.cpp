// `rvinav serve`: the local read-only viewer of runs, evaluations and episodes (src/serve/).
#include <cstdio>

#include "cli/command_registry.h"
#include "serve/http_server.h"

namespace {
using namespace rvinav;

struct ServeArgs {
  std::string data = "data";
  std::string reports;  // experiment reports (docs/results); empty: none served
  HttpServerOptions server;
};

void run_serve(const ServeArgs& a) {
  ViewerApp app(ViewerData(a.data, a.reports));
  HttpServer server(app, a.server);
  // The address goes to stdout first, flushed, so a script (or a test) that starts the server can read it.
  std::printf("serving %s read-only at http://%s:%d/ (Ctrl-C stops)\n", a.data.c_str(), a.server.bind.c_str(), server.port());
  std::fflush(stdout);
  server.run();
}

const cli::CommandRegistrar reg(85, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("serve", "a local read-only web viewer of runs, evaluations and episodes");
  auto a = std::make_shared<ServeArgs>();
  cmd->add_option("--data", a->data, "data root: everything served lies under it")->capture_default_str();
  cmd->add_option("--reports", a->reports, "also serve the experiment reports (*.md) of this folder, e.g. docs/results");
  cmd->add_option("--port", a->server.port, "TCP port (0: any free one)")->check(CLI::Range(0, 65535))->capture_default_str();
  cmd->add_option("--bind", a->server.bind, "address to listen on (another than loopback exposes the data)")
      ->capture_default_str();
  cmd->add_option("--http-threads", a->server.threads, "requests served at once")->check(CLI::Range(1, 64));
  cmd->callback([a] { run_serve(*a); });
});

}  // namespace
