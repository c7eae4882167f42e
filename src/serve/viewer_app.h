#pragma once
// The request handling of `rvinav serve`, without a socket: a decoded request in, a response out, so that
// every route, refusal and limit is testable directly (tests/serve/viewer_app_test.cpp) and the HTTP
// library stays in http_server.cpp. Read-only: GET and HEAD only.
//   /                      the page (embedded: serve/viewer_assets.h)
//   /app.js, /app.css      its script and style
//   /api/index             runs, evaluations and reports (ViewerData::index)
//   /api/curves?dir=       /api/evaluation?dir=&split=&tag=     /api/episode?dir=&split=&tag=&id=
//   /api/view?dir=&split=&tag=&id=&step=[&kind=depth]   the panorama at a step (PNG, rendered again)
//   /api/report?path=      a report's Markdown
//   /files/<path>          a PNG, MP4, JSON or text file under the data folder (streamed by the server)
#include <cstdint>
#include <map>
#include <string>

#include "serve/viewer_data.h"

namespace rvinav {

struct HttpRequest {
  std::string method = "GET";
  std::string path;                           // percent-decoded, as the HTTP library hands it over
  std::map<std::string, std::string> query;   // decoded parameters
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
  std::string file;  // when set: stream this file (its bytes are not in `body`)
};

class ViewerApp {
 public:
  explicit ViewerApp(ViewerData data) : data_(std::move(data)) {}
  // Never throws: refusals are 4xx, a malformed data file a 500 with its one-line message.
  HttpResponse handle(const HttpRequest& request) const;

 private:
  HttpResponse route(const HttpRequest& request) const;
  ViewerData data_;
};

}  // namespace rvinav
