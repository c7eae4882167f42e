#pragma once
// The names the instruction generator may call an object or room type by besides its scene name, per
// phrase bank. A name is used only where it picks out exactly the objects (rooms) the scene name does.
#include <map>
#include <string>
#include <vector>

namespace rvinav::task_detail {

using Names = std::map<std::string, std::vector<std::string>>;
const Names& object_synonyms();     // phrase bank 1 (and 2)
const Names& room_synonyms();       // phrase bank 1 (and 2)
const Names& object_synonyms_v2();  // phrase bank 2's further names
const Names& room_synonyms_v2();

}  // namespace rvinav::task_detail
