// 10,000 random and malformed HTTP requests on loopback (issue 25): no crash, nothing from outside the
// data folder in any answer, and a normal request still answered afterwards. Seeded, so a failure repeats.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "test_support.h"
#include "viewer_fixture.h"

namespace fs = std::filesystem;
using namespace rvinav;

namespace {

// Paths that try to leave the data folder, as the test knows them: dot segments, their percent and
// overlong-UTF-8 encodings, backslashes, absolute paths, NUL bytes, doubled slashes, and very long ones.
std::vector<std::string> traversals(const std::string& outside) {
  std::vector<std::string> dots = {"..", "%2e%2e", "%2E%2E", ".%2e", "%2e.", "%252e%252e", "%c0%ae%c0%ae", "..%00",
                                   "%2e%2e%2f%2e%2e", "....", ". .", "..;", "..\\..", "%5c..%5c.."};
  std::vector<std::string> out;
  for (const std::string& d : dots)
    for (const char* sep : {"/", "%2f", "%2F", "\\", "%5c", "//"}) {
      std::string p;
      for (int i = 0; i < 6; ++i) p += d + sep;
      out.push_back(p + "secret.txt");
      out.push_back(p + "etc/passwd");
    }
  out.push_back(outside);
  out.push_back("/" + outside);
  out.push_back("%2f" + outside.substr(1));
  out.push_back("/etc/passwd");
  out.push_back("figures/plot.png%00.txt");
  out.push_back("figures/plot.png\\0");
  out.push_back("link_out.png");
  out.push_back(std::string(5000, 'a'));
  out.push_back(std::string(20000, '/') + "etc/passwd");
  return out;
}

std::string random_bytes(std::mt19937_64& rng, size_t n) {
  std::string s(n, '\0');
  for (auto& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

}  // namespace

TEST(ViewerFuzz, TenThousandMalformedRequestsNeitherCrashNorLeak) {
  const fs::path root = test::scratch_dir("viewer_fuzz");
  const fs::path data = root / "data";
  fs::create_directories(data / "figures");
  fs::copy(test::viewer_run() / "results", data / "results", fs::copy_options::recursive);
  std::ofstream(data / "figures" / "plot.png") << "PNG-INSIDE";
  // Marker strings that only files outside the data folder hold: an answer containing one leaked.
  const std::string marker = "SECRET-OUTSIDE-DATA-7f3a";
  std::ofstream(root / "secret.txt") << marker;
  fs::create_directories(root / "etc");
  std::ofstream(root / "etc" / "passwd") << marker;
  fs::create_symlink(root / "secret.txt", data / "link_out.png");
  test::ServedViewer v(data);

  const std::vector<std::string> attacks = traversals((root / "secret.txt").string());
  const std::vector<std::string> prefixes = {"/files/", "/api/curves?dir=", "/api/report?path=",
                                             "/api/evaluation?dir=results/oracle-graph&tag=0&split=",
                                             "/api/episode?dir=results/oracle-graph&split=train&tag=0&id=", "/"};
  const std::vector<std::string> methods = {"GET", "HEAD", "POST", "PUT", "DELETE", "OPTIONS", "TRACE", "CONNECT", "G\x01T", ""};
  const std::vector<std::string> headers = {
      "Range: bytes=0-1\r\n", "Range: bytes=99999999999999999999-\r\n", "Range: bytes=-\r\n", "Range: bytes=5-1\r\n",
      "Range: bytes=0-0,1-1,2-2,3-3,4-4,5-5,6-6,7-7,8-8,9-9\r\n", "Content-Length: 99999999999\r\n",
      "Content-Length: -5\r\n", "Transfer-Encoding: chunked\r\n", "Host:\r\n", std::string(9000, 'X') + ": y\r\n",
      "Expect: 100-continue\r\n", "Connection: keep-alive\r\n", "Accept-Encoding: gzip, br\r\n"};
  std::mt19937_64 rng(25);
  auto pick = [&](const auto& v) -> const auto& { return v[rng() % v.size()]; };
  int answered = 0, refused_4xx = 0, ok = 0;
  for (int i = 0; i < 10000; ++i) {
    std::string req;
    switch (i % 5) {
      case 0:  // every traversal pattern in turn, behind every route
        req = "GET " + pick(prefixes) + attacks[(i / 5) % attacks.size()] + " HTTP/1.1\r\nHost: x\r\n\r\n";
        break;
      case 1:  // a random method, route, traversal and header
        req = pick(methods) + " " + pick(prefixes) + pick(attacks) + " HTTP/1." + std::to_string(rng() % 3) + "\r\n" +
              pick(headers) + "\r\n";
        break;
      case 2:  // random bytes after a plausible start
        req = "GET /" + random_bytes(rng, rng() % 300) + "\r\n\r\n";
        break;
      case 3:  // pure garbage
        req = random_bytes(rng, 1 + rng() % 2000);
        break;
      default: {  // a valid request with random mutations (bytes flipped, cut short)
        req = "GET /files/figures/plot.png HTTP/1.1\r\nHost: x\r\n" + pick(headers) + "\r\n";
        for (int k = 0, n = static_cast<int>(rng() % 4); k < n; ++k) req[rng() % req.size()] = static_cast<char>(rng() & 0xff);
        if (rng() % 3 == 0) req.resize(rng() % req.size());
      }
    }
    const std::string r = test::http_exchange(v.port(), req, 10, 1 << 20);
    ASSERT_EQ(r.find(marker), std::string::npos) << "request " << i << " leaked: " << req.substr(0, 200);
    const int status = test::http_status(r);
    if (status > 0) ++answered;
    if (status >= 400 && status < 500) ++refused_4xx;
    if (status == 200 || status == 206) ++ok;
    // Nothing a request can say makes the server fail on its side (5xx) for these files, which are sound.
    ASSERT_TRUE(status < 500 || status == 505 || status == 501) << "request " << i << ": " << r.substr(0, 300)
                                                                << "\nrequest: " << req.substr(0, 300);
  }
  // The server is still there and answers a normal request.
  const std::string r = test::http_get(v.port(), "/files/figures/plot.png");
  EXPECT_EQ(test::http_status(r), 200);
  EXPECT_EQ(test::http_body(r), "PNG-INSIDE");
  EXPECT_GT(answered, 5000);
  EXPECT_GT(refused_4xx, 2000);
  std::printf("fuzz: %d of 10000 answered, %d refused with 4xx, %d served\n", answered, refused_4xx, ok);
}
