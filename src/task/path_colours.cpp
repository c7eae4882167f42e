#include "task/path_colours.h"

namespace rvinav {

nlohmann::json path_colours_json() {
  return {{"reference", hex(path_colour::reference)},
          {"agent", hex(path_colour::agent)},
          {"start", hex(path_colour::start)},
          {"goal", hex(path_colour::goal)}};
}

}  // namespace rvinav
