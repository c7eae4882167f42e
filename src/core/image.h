#pragma once
// Plain row-major images and PNG output (libpng, written atomically).
#include <cstdint>
#include <string>
#include <vector>

namespace rvinav {

template <class T>
struct Image {
  int width = 0, height = 0, channels = 1;
  std::vector<T> data;  // row-major, interleaved channels; row 0 is the top of the picture
  Image() = default;
  Image(int w, int h, int c, T fill = T{}) : width(w), height(h), channels(c),
      data(static_cast<size_t>(w) * h * c, fill) {}
  T& at(int x, int y, int c = 0) { return data[(static_cast<size_t>(y) * width + x) * channels + c]; }
  const T& at(int x, int y, int c = 0) const { return data[(static_cast<size_t>(y) * width + x) * channels + c]; }
};

using ImageU8 = Image<uint8_t>;
using ImageF = Image<float>;

// 8-bit PNG; channels 1 (gray), 3 (RGB) or 4 (RGBA).
void write_png(const std::string& path, const ImageU8& img);
// Reads an 8-bit PNG (gray, RGB or RGBA as stored).
ImageU8 read_png(const std::string& path);

}  // namespace rvinav
