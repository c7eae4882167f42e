#pragma once
// JSON files, plain or gzip-compressed (chosen by a .gz suffix), written atomically.
#include <nlohmann/json.hpp>
#include <string>

namespace rvinav {

// Reads the whole file; gunzips when the name ends in .gz. Errors name the file and the parse position.
std::string read_file(const std::string& path);
nlohmann::json read_json(const std::string& path);

// indent < 0 writes compact JSON. Gzip output is deterministic (no timestamp, no file name).
void write_json(const std::string& path, const nlohmann::json& j, int indent = -1);

std::string gzip_compress(const std::string& data);
std::string gzip_decompress(const std::string& data, const std::string& source);

}  // namespace rvinav
