#include "serve/http_server.h"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "core/error.h"

namespace rvinav {

namespace {

constexpr size_t kChunk = 64 * 1024;  // bytes read per write of a streamed file: the memory a download holds

constexpr size_t kMaxRanges = 8;     // more in one request is refused (each is a part of the answer)

// HTTP ranges that cannot be served from `size` bytes (or too many of them): answered 416, not ignored,
// so that a client asking for bytes past the end learns so instead of getting the whole file.
bool ranges_satisfiable(const httplib::Request& req, size_t size) {
  if (!req.has_header("Range")) return true;
  if (req.ranges.empty() || req.ranges.size() > kMaxRanges) return false;
  for (const auto& [first, last] : req.ranges) {
    if (first < 0) {  // "-N": the last N bytes
      if (last <= 0) return false;
    } else if (static_cast<size_t>(first) >= size || (last >= 0 && last < first)) {
      return false;
    }
  }
  return true;
}

void refuse_range(httplib::Response& res, size_t size) {
  res.status = 416;
  res.set_header("Content-Range", "bytes */" + std::to_string(size));
  res.set_content("range not satisfiable\n", "text/plain");
}

void respond(const ViewerApp& app, const httplib::Request& req, httplib::Response& res) {
  HttpRequest in;
  in.method = req.method;
  in.path = req.path;
  for (const auto& [k, v] : req.params) in.query.emplace(k, v);  // the first of repeated parameters
  HttpResponse out = app.handle(in);
  // httplib cuts the ranges out of the body (or asks the provider for them) but leaves the status to us.
  res.status = out.status == 200 && !req.ranges.empty() ? 206 : out.status;
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Cache-Control", "no-store");
  if (out.file.empty()) {
    if (out.status == 200 && !ranges_satisfiable(req, out.body.size())) return refuse_range(res, out.body.size());
    res.set_content(out.body, out.content_type.c_str());
    return;
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(out.file, ec);
  if (ec) {
    res.status = 404;
    res.set_content("not a file\n", "text/plain");
    return;
  }
  if (!ranges_satisfiable(req, static_cast<size_t>(size))) return refuse_range(res, static_cast<size_t>(size));
  const std::string path = out.file;
  res.set_content_provider(static_cast<size_t>(size), out.content_type,
                           [path](size_t offset, size_t length, httplib::DataSink& sink) {
                             std::ifstream f(path, std::ios::binary);
                             if (!f.seekg(static_cast<std::streamoff>(offset))) return false;
                             std::vector<char> buf(std::min(length, kChunk));
                             f.read(buf.data(), static_cast<std::streamsize>(buf.size()));
                             const std::streamsize got = f.gcount();
                             return got > 0 && sink.write(buf.data(), static_cast<size_t>(got));
                           });
}

}  // namespace

struct HttpServer::Impl {
  httplib::Server server;
  int port = 0;
  std::thread thread;
  std::atomic<bool> finished{false};
};

HttpServer::HttpServer(const ViewerApp& app, const HttpServerOptions& o) : impl_(std::make_unique<Impl>()) {
  httplib::Server& s = impl_->server;
  const int threads = std::max(1, o.threads);
  s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  s.set_payload_max_length(o.max_request_body);
  s.set_read_timeout(o.read_timeout_s, 0);
  s.set_write_timeout(o.read_timeout_s, 0);
  s.set_keep_alive_max_count(100);
  // Every method and path goes to the app, before httplib's own routing (which would answer 404/405 itself).
  s.set_pre_routing_handler([&app](const httplib::Request& req, httplib::Response& res) {
    respond(app, req, res);
    return httplib::Server::HandlerResponse::Handled;
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    res.status = 500;
    res.set_content("internal error\n", "text/plain");
  });
  if (o.port == 0) {
    impl_->port = s.bind_to_any_port(o.bind);
  } else {
    impl_->port = s.bind_to_port(o.bind, o.port) ? o.port : -1;
  }
  if (impl_->port <= 0)
    fail("serve", o.bind + ":" + std::to_string(o.port), "--bind/--port", "cannot listen there (in use, or not an address of this machine)");
}

HttpServer::~HttpServer() { stop(); }

int HttpServer::port() const { return impl_->port; }

void HttpServer::run() { impl_->server.listen_after_bind(); }

// The socket listens from the constructor on, so connections made before the thread accepts wait in
// the backlog.
void HttpServer::start() {
  impl_->thread = std::thread([this] {
    impl_->server.listen_after_bind();
    impl_->finished = true;
  });
}

void HttpServer::stop() {
  // httplib's stop() does nothing before its loop runs: wait until it runs (or has ended) first.
  while (impl_->thread.joinable() && !impl_->finished && !impl_->server.is_running())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

}  // namespace rvinav
