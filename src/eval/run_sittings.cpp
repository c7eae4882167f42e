#include "eval/run_sittings.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/json_io.h"

namespace rvinav {
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

const char* const kFile = "sittings.json";

// The newest modification time under `dir` (seconds since the epoch), leaving the sittings file out.
double newest_mtime(const fs::path& dir) {
  double newest = 0.0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename() == kFile) continue;
    struct stat st {};
    if (lstat(it->path().c_str(), &st) != 0) continue;
    newest = std::max(newest, double(st.st_mtim.tv_sec) + 1e-9 * double(st.st_mtim.tv_nsec));
  }
  return newest;
}

double field(const std::string& file, const Json& sitting, size_t i, const char* key) {
  const std::string record = "sitting " + std::to_string(i);
  if (!sitting.is_object() || !sitting.contains(key)) fail(file, record, key, "missing");
  const Json& v = sitting[key];
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
    fail(file, record, key, "must be a non-negative number of seconds");
  return v.get<double>();
}

}  // namespace

double epoch_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double begin_sitting(const std::string& run_dir, double now_s) {
  const fs::path file = fs::path(run_dir) / kFile;
  Json sittings = Json::array();
  if (fs::exists(file)) {
    Json j = read_json(file.string());
    if (!j.is_object() || !j.contains("sittings") || !j["sittings"].is_array())
      fail(file.string(), "", "sittings", "must be an array of {start, end}");
    sittings = j["sittings"];
  }
  double earlier = 0.0;
  for (size_t i = 0; i < sittings.size(); ++i) {
    const double start = field(file.string(), sittings[i], i, "start");
    if (!sittings[i].contains("end")) {
      if (i + 1 != sittings.size()) fail(file.string(), "sitting " + std::to_string(i), "end", "missing");
      // Not after now (a clock set back), not before its start (nothing saved in that sitting).
      sittings[i]["end"] = std::clamp(newest_mtime(run_dir), start, std::max(start, now_s));
    }
    const double end = field(file.string(), sittings[i], i, "end");
    if (end < start) fail(file.string(), "sitting " + std::to_string(i), "end", "before its start");
    earlier += end - start;
  }
  sittings.push_back(Json{{"start", now_s}});
  write_json(file.string(), Json{{"sittings", sittings}}, 1);
  return earlier;
}

}  // namespace rvinav
