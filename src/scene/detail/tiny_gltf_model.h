#pragma once
// tinygltf as every scene-layer file sees it. Its class layout depends on the TINYGLTF_NO_* macros, so they
// live here once: stb_image decodes base-colour images and stb_image_write encodes the exporter's (both from
// Debian's libstb). The implementation is compiled in tiny_gltf_impl.cpp only.
#include <tiny_gltf.h>

#include "core/geometry.h"

namespace rvinav::detail {

// An accessor of `count` elements of `type` / `component` in buffer view `view`, at `offset` bytes.
inline tinygltf::Accessor gltf_accessor(int view, int component, int type, size_t count, size_t offset = 0) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = offset;
  a.componentType = component;
  a.type = type;
  a.count = count;
  return a;
}

// A float32 VEC3 position accessor with the min / max bounds glTF requires of POSITION.
inline tinygltf::Accessor gltf_positions(int view, size_t count, const Aabb& bounds, size_t offset = 0) {
  tinygltf::Accessor a = gltf_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count, offset);
  a.minValues = {bounds.lo.x, bounds.lo.y, bounds.lo.z};
  a.maxValues = {bounds.hi.x, bounds.hi.y, bounds.hi.z};
  return a;
}

}  // namespace rvinav::detail
