#include "core/error.h"

namespace rvinav {

std::string where(const std::string& file, const std::string& record, const std::string& field,
                  const std::string& problem) {
  std::string out;
  for (const std::string* part : {&file, &record, &field}) {
    if (part->empty()) continue;
    out += *part;
    out += ": ";
  }
  return out + problem;
}

void fail(const std::string& file, const std::string& record, const std::string& field,
          const std::string& problem) {
  throw Error(where(file, record, field, problem));
}

}  // namespace rvinav
