#pragma once
// A white Cairo canvas with text helpers and an atomic PNG write: what the eval layer's figures (training
// curves, grounding figures) draw on.
#include <cairo.h>

#include <string>

#include "core/rgb.h"

namespace rvinav {

class Figure {
 public:
  Figure(int w, int h);
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;
  cairo_t* cr() { return cr_; }
  void colour(const Rgb& c, double a = 1) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, a); }
  // anchor: 0 left, 0.5 centre, 1 right of x; y is the baseline.
  double text(const std::string& s, double x, double y, double size, double anchor = 0, bool bold = false);
  double text_width(const std::string& s, double size);
  void save(const std::string& path);  // atomic; Error naming the path when it cannot be written

 private:
  int w_, h_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace rvinav
