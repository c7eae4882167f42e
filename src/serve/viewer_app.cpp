#include "serve/viewer_app.h"

#include <exception>

#include "core/error.h"
#include "serve/viewer_assets.h"

namespace rvinav {

namespace {

constexpr size_t kMaxPath = 2048;

HttpResponse text(int status, const std::string& message) {
  HttpResponse r;
  r.status = status;
  r.body = message + "\n";
  return r;
}

HttpResponse json(const Json& j) {
  HttpResponse r;
  r.content_type = "application/json";
  r.body = j.dump();
  return r;
}

const std::string& param(const HttpRequest& req, const char* name) {
  auto it = req.query.find(name);
  if (it == req.query.end() || it->second.empty())
    throw ViewerRequestError{400, std::string("parameter ") + name + ": missing"};
  return it->second;
}

}  // namespace

HttpResponse ViewerApp::handle(const HttpRequest& req) const {
  if (req.method != "GET" && req.method != "HEAD") return text(405, "read-only: GET and HEAD only");
  if (req.path.size() > kMaxPath) return text(414, "path too long");
  if (req.path.find('\0') != std::string::npos) return text(400, "NUL in path");
  for (const auto& [k, v] : req.query)
    if (k.size() + v.size() > kMaxPath || v.find('\0') != std::string::npos) return text(400, "bad parameter " + k);
  try {
    return route(req);
  } catch (const ViewerRequestError& e) {
    return text(e.status, e.message);
  } catch (const Error& e) {
    return text(500, e.what());
  } catch (const std::exception& e) {
    return text(500, std::string("internal error: ") + e.what());
  }
}

HttpResponse ViewerApp::route(const HttpRequest& req) const {
  const std::string& p = req.path;
  if (p == "/" || p == "/index.html") {
    HttpResponse r;
    r.content_type = "text/html; charset=utf-8";
    r.body = viewer_asset("index.html");
    return r;
  }
  if (p == "/app.js" || p == "/app.css") {
    HttpResponse r;
    r.content_type = p == "/app.js" ? "text/javascript; charset=utf-8" : "text/css; charset=utf-8";
    r.body = viewer_asset(p.substr(1));
    return r;
  }
  if (p == "/api/index") return json(data_.index());
  if (p == "/api/curves") return json(data_.curves(param(req, "dir")));
  if (p == "/api/evaluation") return json(data_.evaluation(param(req, "dir"), param(req, "split"), param(req, "tag")));
  if (p == "/api/episode")
    return json(data_.episode(param(req, "dir"), param(req, "split"), param(req, "tag"), param(req, "id")));
  if (p == "/api/view") {
    HttpResponse r;
    r.content_type = "image/png";
    auto kind = req.query.find("kind");
    const bool depth = kind != req.query.end() && kind->second == "depth";
    r.body = data_.view_png(param(req, "dir"), param(req, "split"), param(req, "tag"), param(req, "id"), param(req, "step"), depth);
    return r;
  }
  if (p == "/api/report") {
    HttpResponse r;
    r.content_type = "text/markdown; charset=utf-8";
    r.body = data_.report(param(req, "path"));
    return r;
  }
  const std::string files = "/files/";
  if (p.rfind(files, 0) == 0) {
    HttpResponse r;
    r.file = data_.file(p.substr(files.size()));
    r.content_type = served_content_type(r.file);
    return r;
  }
  return text(404, "no such page");
}

}  // namespace rvinav
