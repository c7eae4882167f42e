#include "eval/figure_canvas.h"

#include "core/atomic_file.h"
#include "core/error.h"

namespace rvinav {

Figure::Figure(int w, int h) : w_(w), h_(h) {
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Figure::~Figure() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

double Figure::text(const std::string& s, double x, double y, double size, double anchor, bool bold) {
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, s.c_str(), &ext);
  cairo_move_to(cr_, x - anchor * ext.x_advance, y);
  cairo_show_text(cr_, s.c_str());
  return ext.x_advance;
}

double Figure::text_width(const std::string& s, double size) {
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, s.c_str(), &ext);
  return ext.x_advance;
}

void Figure::save(const std::string& path) {
  write_atomic_with(path, [&](const std::string& tmp) {
    cairo_surface_flush(surface_);
    if (cairo_surface_write_to_png(surface_, tmp.c_str()) != CAIRO_STATUS_SUCCESS) fail(path, "", "", "cannot write PNG");
  });
}

}  // namespace rvinav
