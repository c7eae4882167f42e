#include "viewer_fixture.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "core/json_io.h"
#include "model/checkpoint.h"
#include "model/policy.h"
#include "test_support.h"
#include "train/frozen_encoders.h"

namespace fs = std::filesystem;

namespace rvinav::test {

namespace {

void run_rvinav(const std::string& args, const fs::path& log) {
  const std::string cmd = rvinav_binary() + " --log-level warn " + args + " > " + log.string() + " 2>&1";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("rvinav " + args + " failed:\n" + read_text(log));
}

fs::path make_run() {
  const fs::path root = scratch_dir("viewer_run");
  const std::string R = root.string();
  const fs::path log = root / "log.txt";
  run_rvinav("scenes generate --out " + R + "/scene_datasets/synth --count 3 --seed 0", log);
  run_rvinav("--set episodes.min_geodesic=4 --set episodes.max_geodesic=8 episodes generate --scenes " + R +
                 "/scene_datasets/synth --out " + R + "/datasets/r2r_synth --per-scene 4",
             log);
  run_rvinav("--set sim.num_views=4 eval --data " + R + " --agent oracle-graph --split train --episodes 4 --record-steps --video " + R +
                 "/results/oracle-graph/videos --video-ids 2",
             log);
  // An untrained tiny ISR checkpoint (low-level space) over random 4-view encoders, evaluated with step
  // records: its steps carry the true and predicted ego maps (the oracle's carry none). Episodes end after 30
  // actions, where an untrained policy rarely stops by itself.
  {
    fs::create_directories(root / "encoders");
    fs::create_directories(root / "checkpoints" / "isr-tiny");
    torch::manual_seed(0);
    FrozenEncoders enc(std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{3, 16, 8}),
                       std::make_unique<model::CnnImageEncoder>(model::CnnEncoderOptions{1, 8, 8}));
    enc.save(R + "/encoders/random.pt");
    auto o = model::preset_options("tiny");
    o.rgb_dim = 16;
    o.depth_dim = 8;
    const Json episodes = read_json(R + "/datasets/r2r_synth/train/train.json.gz");
    o.vocab_size = static_cast<int>(episodes.at("instruction_vocab").at("word_list").size());
    auto policy = model::make_policy(o);
    model::TrainCounters counters;
    counters.extra["encoders_fingerprint"] = enc.weights_fingerprint();
    model::save_checkpoint(R + "/checkpoints/isr-tiny/ckpt.0.pt", *policy, nullptr, counters);
  }
  run_rvinav("--set sim.num_views=4 --set sim.max_steps=30 eval --data " + R + " --agent ckpt:" + R +
                 "/checkpoints/isr-tiny/ckpt.0.pt --encoders " + R + "/encoders/random.pt --split train --episodes 2 "
                 "--run isr-tiny --record-steps",
             log);
  // A training log as the trainer writes it (train/trainer.cpp): train lines with loss terms, one validation.
  fs::create_directories(root / "checkpoints" / "tiny");
  std::ofstream f(root / "checkpoints" / "tiny" / "train_log.jsonl");
  for (int step = 1; step <= 30; ++step)
    f << R"({"type": "train", "step": )" << step << R"(, "epoch": 0, "stage": 1, "lr": 0.0005, "grad_norm": 1.5, )"
      << R"("loss": {"total": )" << 3.0 / step << R"(, "action": )" << 2.0 / step << "}}\n";
  f << R"({"type": "val", "step": 30, "epoch": 0, "stage": 1, "split": "val_unseen", "episodes": 4, "metrics": {"success": 0.25, "spl": 0.2}})"
    << "\n";
  return root;
}

}  // namespace

const fs::path& viewer_run() {
  static const fs::path root = make_run();
  return root;
}

std::string viewer_episode_id(const std::string& run) {
  const fs::path dir = viewer_run() / "results" / run;
  for (const auto& f : fs::directory_iterator(dir))
    if (f.path().filename().string().rfind("stats_ep_ckpt_", 0) == 0) return read_json(f.path().string()).begin().key();
  throw std::runtime_error("no per-episode stats in " + dir.string());
}

namespace {

// Whether `got` holds one whole response (headers and Content-Length bytes; a HEAD's has no body).
bool response_complete(const std::string& got, bool head) {
  size_t from = 0;
  while (got.compare(from, 12, "HTTP/1.1 100") == 0) {  // "100 Continue" comes before the real answer
    const size_t e = got.find("\r\n\r\n", from);
    if (e == std::string::npos) return false;
    from = e + 4;
  }
  const size_t end = got.find("\r\n\r\n", from);
  if (end == std::string::npos) return false;
  if (head) return true;
  std::string headers = got.substr(from, end - from);
  for (auto& c : headers) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const size_t cl = headers.find("\r\ncontent-length:");
  if (cl == std::string::npos) return false;  // read until the server closes
  return got.size() - (end + 4) >= std::strtoull(headers.c_str() + cl + 17, nullptr, 10);
}

}  // namespace

// httplib answers nothing to a client that has closed its sending side (it checks the socket before
// writing), so the sending side stays open while an answer may come: it is closed at once only when the
// request has no end of headers (the server would wait for more), else after a second of silence.
std::string http_exchange(int port, const std::string& request, double timeout_s, size_t max_bytes) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return "";
  }
  timeval tv{static_cast<time_t>(timeout_s), 0};
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may close early on a request it refuses
    sent += static_cast<size_t>(n);
  }
  bool shut = request.find("\r\n\r\n") == std::string::npos;
  if (shut) ::shutdown(fd, SHUT_WR);
  const bool head = request.rfind("HEAD ", 0) == 0;
  std::string out;
  char buf[65536];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline && out.size() < max_bytes && !response_complete(out, head)) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, shut ? 200 : 1000);
    if (ready == 0) {
      if (!shut) ::shutdown(fd, SHUT_WR);
      shut = true;
      continue;
    }
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return out;
}

int http_status(const std::string& response) {
  if (response.rfind("HTTP/1.", 0) != 0 || response.size() < 12) return -1;
  return std::atoi(response.c_str() + 9);
}

std::string http_body(const std::string& response) {
  const size_t at = response.find("\r\n\r\n");
  return at == std::string::npos ? "" : response.substr(at + 4);
}

std::string http_get(int port, const std::string& target, const std::string& extra_headers) {
  return http_exchange(port, "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" + extra_headers + "\r\n");
}

ServedViewer::ServedViewer(const fs::path& data, const std::string& reports) : app(ViewerData(data.string(), reports)) {
  HttpServerOptions o;
  o.port = 0;
  o.threads = 2;
  server = std::make_unique<HttpServer>(app, o);
  server->start();
}

}  // namespace rvinav::test
