#include "task/step_record.h"

namespace rvinav {

Json step_records_json(const StepRecords& records) {
  Json out = Json::object();
  for (const auto& [id, steps] : records) {
    Json list = Json::array();
    for (const StepRecord& s : steps) {
      Json j = s.details.is_object() ? s.details : Json::object();
      j["action"] = s.action;
      j["position"] = {s.position.x, s.position.y, s.position.z};
      j["heading"] = s.heading;
      j["collided"] = s.collided;
      list.push_back(std::move(j));
    }
    out[id] = std::move(list);
  }
  return out;
}

}  // namespace rvinav
