// `rvinav serve`'s request handling without a socket: ViewerApp::handle (serve/viewer_app.h) on one request
// decoded from the input, over the small real data folder scripts/fuzz.sh writes once into
// build-fuzz/serve_data/: data/ (a generated run: three houses, their episodes, an oracle-graph evaluation
// with step records, waypoint decisions and a video, a copy of it whose steps carry ego maps, a training log,
// a figure) and reports/ (a Markdown report), with files outside data/ and links in data/ and reports/ that
// lead to them (build-fuzz/serve_data/outside/). The folder is $RVINAV_FUZZ_SERVE_DATA (fuzz.sh sets it),
// else serve_data/ beside the harness's folder (build-fuzz/fuzz/../serve_data).
//
// Input: fields separated by '\n', each taken as it is (no escapes):
//   field 1       the method ("GET", "HEAD", or anything else)
//   field 2       the path as cpp-httplib hands it over after percent-decoding: any bytes, NUL included
//   fields 3...   one query parameter each, "key=value" split at the first '=' (no '=': an empty value); the
//                 first of repeated keys is kept, as http_server.cpp does
// Missing fields are empty. A '\n' cannot appear inside a field; nothing in the request handling treats it
// differently from any other byte.
//
// Findings, besides a crash, a hang and an ASan / UBSan report:
// - any exception escaping handle() (it promises never to throw);
// - a status outside 200-599;
// - a response `file` (what the server would stream) that is not, once canonicalised (every link
//   followed), a regular file inside the canonical data folder, or that comes with a status other than 200
//   or a content type other than served_content_type's: the security property, nothing outside --data is
//   ever served;
// - a body that holds what only the files outside data/ hold (kOutside, raw in any body, JSON-escaped in a
//   JSON body; a request field cannot produce either, since fields hold no '\n' and a JSON body escapes a
//   field's backslash), or the outside stats file's kOutsideSuccess in a JSON body, which a field cannot
//   produce since JSON escapes a field's quotes.
// With RVINAV_FUZZ_HTTP_PRINT set, each request's status, route and body size go to stderr (to see which
// seeds reach their route: `build-fuzz/fuzz/http_request_fuzz build-fuzz/seeds/http_request/*`).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "serve/viewer_app.h"

namespace {

namespace fs = std::filesystem;

// What scripts/fuzz.sh writes into the files outside data/ (keep the two in step).
const std::string kOutside = "outside the data folder\nrvinav-fuzz-secret";
const std::string kOutsideJson = "outside the data folder\\nrvinav-fuzz-secret";
const std::string kOutsideSuccess = "\"success\":0.918273645";

[[noreturn]] void finding(const std::string& what, const rvinav::HttpRequest& req, const rvinav::HttpResponse* r) {
  std::fprintf(stderr, "http_request: FINDING: %s\n  method: %s\n  path (%zu bytes): %.300s\n", what.c_str(),
               req.method.c_str(), req.path.size(), req.path.c_str());
  for (const auto& [k, v] : req.query) std::fprintf(stderr, "  query: %.200s = %.200s\n", k.c_str(), v.c_str());
  if (r)
    std::fprintf(stderr, "  status %d, type %s, file '%s', body: %.300s\n", r->status, r->content_type.c_str(),
                 r->file.c_str(), r->body.c_str());
  std::abort();
}

std::string serve_data_folder() {
  if (const char* p = std::getenv("RVINAV_FUZZ_SERVE_DATA")) return p;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : (exe.parent_path().parent_path() / "serve_data").string();
}

struct Served {
  std::string data;  // canonical
  rvinav::ViewerApp app;
};

const Served& served() {
  static const Served s = [] {
    const std::string folder = serve_data_folder();
    std::error_code ec;
    if (folder.empty() || !fs::is_directory(fs::path(folder) / "data", ec) ||
        !fs::is_directory(fs::path(folder) / "reports", ec)) {
      std::fprintf(stderr, "http_request: no data folder '%s' (set RVINAV_FUZZ_SERVE_DATA or run scripts/fuzz.sh --build-only)\n",
                   folder.c_str());
      std::exit(2);
    }
    const std::string data = fs::canonical(fs::path(folder) / "data").string();
    return Served{data, rvinav::ViewerApp(rvinav::ViewerData(data, (fs::path(folder) / "reports").string()))};
  }();
  return s;
}

rvinav::HttpRequest decode(const uint8_t* bytes, size_t size) {
  rvinav::HttpRequest req;
  req.method.clear();
  const std::string in(reinterpret_cast<const char*>(bytes), size);
  size_t from = 0;
  for (int field = 0; from <= in.size(); ++field) {
    size_t end = in.find('\n', from);
    if (end == std::string::npos) end = in.size();
    const std::string f = in.substr(from, end - from);
    if (field == 0) {
      req.method = f;
    } else if (field == 1) {
      req.path = f;
    } else {
      const size_t eq = f.find('=');
      if (eq == std::string::npos)
        req.query.emplace(f, "");
      else
        req.query.emplace(f.substr(0, eq), f.substr(eq + 1));
    }
    from = end + 1;
  }
  return req;
}

bool inside(const fs::path& p, const fs::path& root) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == p.end() || *r != *q) return false;
  return q != p.end();  // strictly below the root, not the root itself
}

void check(const rvinav::HttpRequest& req, const rvinav::HttpResponse& r) {
  if (r.status < 200 || r.status > 599) finding("status outside 200-599", req, &r);
  if (!r.file.empty()) {
    std::error_code ec;
    const fs::path canonical = fs::canonical(r.file, ec);
    if (ec) finding("served file cannot be canonicalised: " + ec.message(), req, &r);
    if (!inside(canonical, served().data)) finding("served file outside the data folder: " + canonical.string(), req, &r);
    if (!fs::is_regular_file(canonical, ec)) finding("served file is not a regular file", req, &r);
    if (r.status != 200) finding("a file with a status other than 200", req, &r);
    const std::string type = rvinav::served_content_type(r.file);
    if (type.empty() || type != r.content_type) finding("served file of a type that is not served", req, &r);
    if (!r.body.empty()) finding("a file and a body", req, &r);
  }
  if (r.body.find(kOutside) != std::string::npos) finding("body holds a file from outside the data folder", req, &r);
  if (r.content_type == "application/json" &&
      (r.body.find(kOutsideJson) != std::string::npos || r.body.find(kOutsideSuccess) != std::string::npos))
    finding("JSON body holds what a file outside the data folder holds", req, &r);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)served();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const rvinav::HttpRequest req = decode(data, size);
  rvinav::HttpResponse r;
  try {
    r = served().app.handle(req);
  } catch (const std::exception& e) {
    finding(std::string("exception escaped handle(): ") + e.what(), req, nullptr);
  } catch (...) {
    finding("a non-std exception escaped handle()", req, nullptr);
  }
  check(req, r);
  static const bool print = std::getenv("RVINAV_FUZZ_HTTP_PRINT") != nullptr;
  if (print)
    std::fprintf(stderr, "http_request: %d %s %.80s (%zu query) -> %zu bytes%s\n", r.status, req.method.c_str(),
                 req.path.c_str(), req.query.size(), r.body.size(), r.file.empty() ? "" : " + file");
  return 0;
}
