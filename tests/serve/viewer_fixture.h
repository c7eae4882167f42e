#pragma once
// What the viewer's tests share: a small generated run (3 houses, episodes, an oracle-graph evaluation
// with per-step records, a video of episode 2, an untrained ISR checkpoint's evaluation with per-step ego
// maps, and a training log in the trainer's format), a raw-socket HTTP exchange (the
// fuzz test sends bytes no client library would), and the server on a free loopback port.
#include <filesystem>
#include <memory>
#include <string>

#include "serve/http_server.h"

namespace rvinav::test {

// The data folder of the generated run (made once per test binary, with `rvinav` itself); its evaluations
// are results/oracle-graph (split train, tag 0) and results/isr-tiny (an untrained ISR checkpoint, split
// train, whose step records carry ego maps), its training log checkpoints/tiny/train_log.jsonl.
const std::filesystem::path& viewer_run();

// The first episode id of an evaluation of that run.
std::string viewer_episode_id(const std::string& run = "oracle-graph");

// Sends `request` as it is to 127.0.0.1:port, closes the sending side and returns everything the server
// answered until it closed (at most `max_bytes`; "" when nothing came within `timeout_s`).
std::string http_exchange(int port, const std::string& request, double timeout_s = 10, size_t max_bytes = 64 << 20);

// "HTTP/1.1 200 OK\r\n..." → 200; -1 when the answer is not an HTTP status line.
int http_status(const std::string& response);
// The body after the blank line ("" when there is none).
std::string http_body(const std::string& response);

// A GET with Connection: close.
std::string http_get(int port, const std::string& target, const std::string& extra_headers = "");

// The viewer of `data` served on a free loopback port until destroyed.
struct ServedViewer {
  explicit ServedViewer(const std::filesystem::path& data, const std::string& reports = "");
  ViewerApp app;
  std::unique_ptr<HttpServer> server;
  int port() const { return server->port(); }
};

}  // namespace rvinav::test
