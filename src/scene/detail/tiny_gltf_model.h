#pragma once
// tinygltf as every scene-layer file sees it. Its class layout depends on the TINYGLTF_NO_* macros, so they
// live here once: stb_image decodes base-colour images and stb_image_write encodes the exporter's (both from
// Debian's libstb). The implementation is compiled in tiny_gltf_impl.cpp only.
#include <tiny_gltf.h>
