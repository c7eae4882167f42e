#include "core/json_io.h"

#include <zlib.h>

#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/strings.h"

namespace rvinav {

std::string gzip_compress(const std::string& data) {
  z_stream zs{};
  // windowBits 15 + 16 selects a gzip wrapper; deflateInit2 writes mtime 0 so output is reproducible.
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error("gzip: deflateInit2 failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  std::string out;
  char buf[1 << 16];
  int ret;
  do {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof(buf);
    ret = deflate(&zs, Z_FINISH);
    out.append(buf, sizeof(buf) - zs.avail_out);
  } while (ret == Z_OK);
  deflateEnd(&zs);
  if (ret != Z_STREAM_END) throw Error("gzip: compression failed");
  return out;
}

std::string gzip_decompress(const std::string& data, const std::string& source) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) fail(source, "", "", "inflateInit2 failed");
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  std::string out;
  char buf[1 << 16];
  int ret;
  do {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof(buf);
    ret = inflate(&zs, Z_NO_FLUSH);
    if (ret != Z_OK && ret != Z_STREAM_END) {
      inflateEnd(&zs);
      fail(source, "", "", "corrupt or truncated gzip data");
    }
    out.append(buf, sizeof(buf) - zs.avail_out);
  } while (ret != Z_STREAM_END && zs.avail_in > 0);
  const uInt trailing = zs.avail_in;
  inflateEnd(&zs);
  if (ret != Z_STREAM_END) fail(source, "", "", "truncated gzip data");
  // Bytes after the gzip member are not data: a file with something appended is corrupt, not a dataset.
  if (trailing > 0) fail(source, "", "", std::to_string(trailing) + " bytes of trailing garbage after the gzip data");
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "", "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string data = ss.str();
  if (ends_with(path, ".gz")) return gzip_decompress(data, path);
  return data;
}

nlohmann::json read_json(const std::string& path) {
  std::string text = read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range.406 for a number that overflows a double (1e999).
    fail(path, "", "", std::string("invalid JSON: ") + e.what());
  }
}

void write_json(const std::string& path, const nlohmann::json& j, int indent) {
  std::string text = indent < 0 ? j.dump() : j.dump(indent);
  if (ends_with(path, ".gz")) text = gzip_compress(text);
  write_file_atomic(path, text);
}

}  // namespace rvinav
