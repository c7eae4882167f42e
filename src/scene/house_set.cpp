#include "scene/house_set.h"

#include <atomic>
#include <filesystem>

#include "core/progress.h"
#include "core/threads.h"
#include "scene/scene_io.h"

namespace rvinav {

HouseSetSummary generate_house_set(const HouseGenerator& gen, const std::string& out, uint64_t first, int64_t count) {
  std::filesystem::create_directories(out);
  Progress bar("scenes generate", count, "scenes");
  std::atomic<int64_t> objects{0}, rooms{0};
  parallel_for(static_cast<size_t>(count), [&](size_t i) {
    Scene s = gen.generate(first + i);
    save_scene(s, out);
    objects += static_cast<int64_t>(s.objects.size());
    rooms += static_cast<int64_t>(s.rooms.size());
    bar.tick();
  });
  bar.finish();
  HouseSetSummary sum;
  sum.scenes = count;
  if (count > 0) {
    sum.mean_rooms = static_cast<double>(rooms) / static_cast<double>(count);
    sum.mean_objects = static_cast<double>(objects) / static_cast<double>(count);
  }
  return sum;
}

}  // namespace rvinav
