#pragma once
// The socket side of `rvinav serve`: cpp-httplib (behind a pimpl; this is the only file pair that knows
// it) hands every request, whatever its method or path, to one ViewerApp, and streams /files/ in chunks
// with HTTP ranges (an unsatisfiable range gets 416). Safe defaults: loopback only, small request bodies,
// short read timeouts, a fixed thread pool.
#include <memory>
#include <string>

#include "serve/viewer_app.h"

namespace rvinav {

struct HttpServerOptions {
  std::string bind = "127.0.0.1";  // another address only when the user asks (--bind)
  int port = 8000;                 // 0: any free port (tests); port() tells which
  int threads = 4;
  size_t max_request_body = 64 * 1024;  // bytes; the viewer takes no bodies, this bounds what is read
  int read_timeout_s = 5;
};

class HttpServer {
 public:
  // Binds (Error naming the address when it cannot) but does not serve yet.
  HttpServer(const ViewerApp& app, const HttpServerOptions& options);
  ~HttpServer();  // stops and joins
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  int port() const;
  void run();    // serves until stop() (from another thread or a signal handler's flag)
  void start();  // serves on a background thread
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rvinav
