#pragma once
// Matterport3D's `<scan>.house` (niessner/Matterport data_organization.md, "house_segmentations"): ASCII,
// the line "ASCII 1.1", then one record per line, fields separated by spaces, its type the first letter:
//   H name label #images #panoramas #vertices #surfaces #segments #objects #categories #regions #portals
//     #levels 0 0 0 0 0 xlo ylo zlo xhi yhi zhi 0 0 0 0 0
//   L level_index #regions label px py pz xlo ylo zlo xhi yhi zhi 0 0 0 0 0
//   R region_index level_index 0 0 label px py pz xlo ylo zlo xhi yhi zhi height 0 0 0 0
//   P portal_index region0_index region1_index label xlo ylo zlo xhi yhi zhi 0 0 0 0
//   S surface_index region_index 0 label px py pz nx ny nz xlo ylo zlo xhi yhi zhi 0 0 0 0 0
//   V vertex_index surface_index label px py pz nx ny nz 0 0 0
//   C category_index label_id label_name mpcat40_id mpcat40_name 0 0 0 0 0   (spaces in names as '#')
//   O object_index region_index category_index px py pz a0x a0y a0z a1x a1y a1z r0 r1 r2 0 0 0 0 0 0 0 0
//   E segment_index object_index id area px py pz xlo ylo zlo xhi yhi zhi 0 0 0 0 0
// Indices count from 0 in file order; the H counts say how many of each follow. Coordinates are in the
// file's axes (z-up for MP3D). Only what rvinav uses is kept; I (image) records and P records that are
// panoramas (a name, not an index, after the P) are skipped.
#include <string>
#include <vector>

#include "core/geometry.h"

namespace rvinav {

struct Mp3dRegion {
  int level = -1;
  char label = '-';      // region type letter (mp3d_region_type)
  Vec3 position;
  Aabb box;              // file axes
  double height = 0;     // 0 when the file gives none
  std::vector<std::vector<Vec3>> surfaces;  // each S record's V vertices in order (its outline)
};

struct Mp3dCategory {
  int label_id = -1;
  std::string label_name;  // raw name, '#' read back as ' '
  int mpcat40 = 0;         // 0 ... 41
  std::string mpcat40_name;
};

struct Mp3dObject {
  int region = -1, category = -1;  // indices into regions / categories, -1 for none
  Vec3 center, axis0, axis1, radii;  // oriented box: centre, two axes, half extents along a0, a1, a0 x a1
};

struct Mp3dPortal {
  int region0 = -1, region1 = -1;
  Aabb box;
};

struct Mp3dHouse {
  std::string name;
  std::vector<Mp3dRegion> regions;
  std::vector<Mp3dCategory> categories;
  std::vector<Mp3dObject> objects;
  std::vector<Mp3dPortal> portals;
  int levels = 0, segments = 0;
};

// Reads and checks the file: header, field counts, numbers, index order, back references and the H
// counts. Errors are one line: "<file>: line N: <field>: <problem>".
Mp3dHouse read_mp3d_house(const std::string& path);

// The room type rvinav uses for a region label letter: rvinav's own names where they exist ("bathroom",
// "bedroom", "closet", "dining room", "entryway", "family room", "hallway", "laundry room", "kitchen",
// "living room", "office"), MP3D's words otherwise ("garage", "toilet", "porch", ...); "" for an unknown
// letter. mp3d_region_label is the inverse on rvinav's names ('z', other room, for any other type).
std::string mp3d_region_type(char label);
char mp3d_region_label(const std::string& room_type);

// The text of a .house file for `house` (regions with one surface each when they have an outline); the
// exporter's output format. H's bounding box is the union of the regions'.
std::string mp3d_house_text(const Mp3dHouse& house);

}  // namespace rvinav
