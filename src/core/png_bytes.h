#pragma once
// PNG bytes in memory (the viewer answers with them; write_png in core/image.h writes the same bytes to a
// file). Kept out of image.h, which almost every translation unit includes.
#include <string>

#include "core/image.h"

namespace rvinav {

// 8-bit PNG of `img` (channels 1, 3 or 4); `source` names the image in errors.
std::string encode_png(const ImageU8& img, const std::string& source = "image");

}  // namespace rvinav
