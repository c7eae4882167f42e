#include "scene/mpcat40.h"

namespace rvinav {
namespace {

struct Entry {
  const char* name;
  uint8_t r, g, b;
};

// Names from DESIGN §4; colours from Matterport3D's mpcat40.tsv palette.
constexpr Entry kTable[kNumMpcat40] = {
    {"void", 255, 255, 255},        {"wall", 174, 199, 232},         {"floor", 112, 128, 144},
    {"chair", 152, 223, 138},       {"door", 197, 176, 213},         {"table", 255, 127, 14},
    {"picture", 214, 39, 40},       {"cabinet", 31, 119, 180},       {"cushion", 188, 189, 34},
    {"window", 255, 152, 150},      {"sofa", 44, 160, 44},           {"bed", 227, 119, 194},
    {"curtain", 222, 158, 214},     {"chest_of_drawers", 148, 103, 189}, {"plant", 140, 162, 82},
    {"sink", 132, 60, 57},          {"stairs", 158, 218, 229},       {"ceiling", 156, 158, 222},
    {"toilet", 231, 150, 156},      {"stool", 99, 121, 57},          {"towel", 140, 86, 75},
    {"mirror", 219, 219, 141},      {"tv_monitor", 214, 97, 107},    {"shower", 206, 219, 156},
    {"column", 231, 186, 82},       {"bathtub", 57, 59, 121},        {"counter", 165, 81, 148},
    {"fireplace", 173, 73, 74},     {"lighting", 181, 207, 107},     {"beam", 82, 84, 163},
    {"railing", 189, 158, 57},      {"shelving", 196, 156, 148},     {"blinds", 247, 182, 210},
    {"gym_equipment", 107, 110, 207}, {"seating", 255, 187, 120},    {"board_panel", 199, 199, 199},
    {"furniture", 140, 140, 140},   {"appliances", 91, 163, 138},    {"clothes", 100, 85, 144},
    {"objects", 178, 127, 135},     {"misc", 120, 183, 101},         {"unlabeled", 0, 0, 0},
};

}  // namespace

std::string_view mpcat40_name(int index) {
  if (index < 0 || index >= kNumMpcat40) return "invalid";
  return kTable[index].name;
}

std::optional<int> mpcat40_index(std::string_view name) {
  for (int i = 0; i < kNumMpcat40; ++i)
    if (name == kTable[i].name) return i;
  return std::nullopt;
}

std::array<uint8_t, 3> mpcat40_color(int index) {
  if (index < 0 || index >= kNumMpcat40) return {0, 0, 0};
  return {kTable[index].r, kTable[index].g, kTable[index].b};
}

bool mpcat40_is_structural(int index) {
  switch (index) {
    case kMpcatVoid: case kMpcatWall: case kMpcatFloor: case kMpcatCeiling: case kMpcatDoor:
    case kMpcatWindow: case kMpcatStairs: case kMpcatColumn: case kMpcatBeam: case kMpcatRailing:
      return true;
    default:
      return false;
  }
}

const std::vector<int>& objectnav_goal_categories() {
  static const std::vector<int> cats = {
      kMpcatChair, kMpcatTable, kMpcatPicture, kMpcatCabinet, kMpcatCushion, kMpcatSofa, kMpcatBed,
      kMpcatChestOfDrawers, kMpcatPlant, kMpcatSink, kMpcatToilet, kMpcatStool, kMpcatTowel, kMpcatTvMonitor,
      kMpcatShower, kMpcatBathtub, kMpcatCounter, kMpcatFireplace, kMpcatGymEquipment, kMpcatSeating,
      kMpcatClothes};
  return cats;
}

}  // namespace rvinav
