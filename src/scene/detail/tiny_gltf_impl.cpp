// The one translation unit that compiles tinygltf's implementation (stb's comes from libstb).
#define TINYGLTF_IMPLEMENTATION
#include "scene/detail/tiny_gltf_model.h"
