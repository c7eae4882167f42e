#pragma once
// rvinav::Error: bad user input, files and data. The message names the file, the record and the field;
// `main` prints it on one line and exits 2.
#include <stdexcept>
#include <string>

namespace rvinav {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// "file: record: field: problem" with empty parts left out.
std::string where(const std::string& file, const std::string& record, const std::string& field,
                  const std::string& problem);

[[noreturn]] void fail(const std::string& file, const std::string& record, const std::string& field,
                       const std::string& problem);

}  // namespace rvinav
