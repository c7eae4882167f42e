#pragma once
// The mpcat40 category table (DESIGN §4): index, name, and the palette Matterport3D uses for semantic
// pictures. 0 void ... 40 misc, 41 unlabeled.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rvinav {

constexpr int kNumMpcat40 = 42;  // indices 0..41
constexpr int kMpcatVoid = 0, kMpcatWall = 1, kMpcatFloor = 2, kMpcatChair = 3, kMpcatDoor = 4, kMpcatTable = 5,
              kMpcatPicture = 6, kMpcatCabinet = 7, kMpcatCushion = 8, kMpcatWindow = 9, kMpcatSofa = 10,
              kMpcatBed = 11, kMpcatCurtain = 12, kMpcatChestOfDrawers = 13, kMpcatPlant = 14, kMpcatSink = 15,
              kMpcatStairs = 16, kMpcatCeiling = 17, kMpcatToilet = 18, kMpcatStool = 19, kMpcatTowel = 20,
              kMpcatMirror = 21, kMpcatTvMonitor = 22, kMpcatShower = 23, kMpcatColumn = 24, kMpcatBathtub = 25,
              kMpcatCounter = 26, kMpcatFireplace = 27, kMpcatLighting = 28, kMpcatBeam = 29, kMpcatRailing = 30,
              kMpcatShelving = 31, kMpcatBlinds = 32, kMpcatGymEquipment = 33, kMpcatSeating = 34,
              kMpcatBoardPanel = 35, kMpcatFurniture = 36, kMpcatAppliances = 37, kMpcatClothes = 38,
              kMpcatObjects = 39, kMpcatMisc = 40, kMpcatUnlabeled = 41;

std::string_view mpcat40_name(int index);                 // "chest_of_drawers"
std::optional<int> mpcat40_index(std::string_view name);  // inverse of mpcat40_name
std::array<uint8_t, 3> mpcat40_color(int index);          // palette for semantic PNGs

// Structural categories: wall, floor, ceiling, door, window, stairs, column, beam, railing, void.
bool mpcat40_is_structural(int index);

// The 21 ObjectNav goal categories, in DESIGN §4's order.
const std::vector<int>& objectnav_goal_categories();

}  // namespace rvinav
