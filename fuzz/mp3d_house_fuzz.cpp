// read_mp3d_house on arbitrary bytes (Matterport3D's `<scan>.house`), and the text the exporter writes
// for what it read must read back.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "fuzz_support.h"
#include "scene/mp3d_house.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rvinav::fuzz::write_input(data, size, "scan.house");
  rvinav::Mp3dHouse house;
  try {
    house = rvinav::read_mp3d_house(path);
  } catch (const rvinav::Error&) {
    return 0;
  }
  for (const auto& r : house.regions) (void)rvinav::mp3d_region_type(r.label);
  const std::string again = rvinav::fuzz::scratch_dir() + "/again.house";
  rvinav::fuzz::write_bytes(again, rvinav::mp3d_house_text(house).data(), rvinav::mp3d_house_text(house).size());
  try {
    const rvinav::Mp3dHouse back = rvinav::read_mp3d_house(again);
    if (back.regions.size() != house.regions.size() || back.objects.size() != house.objects.size()) std::abort();
  } catch (const rvinav::Error&) {
    std::abort();  // the writer wrote something its reader refuses
  }
  return 0;
}
