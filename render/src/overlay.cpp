// Frame overlays, drawn with Cairo into the RGBA frame.
#include "cmasim/render/overlay.hpp"

#include <cstdio>

#include "cairo_canvas.hpp"

namespace cmasim::render {

void draw_time_stamp(RgbaImage& image, double t_s) {
  if (image.width < 16 || image.height < 16) return;
  char text[48];
  std::snprintf(text, sizeof text, "t = %.2f s", t_s);
  CairoCanvas canvas(image);
  cairo_t* cr = canvas.cr();
  const double size = std::max(11.0, image.height / 32.0);
  canvas.font(size, false);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text, &ext);
  const double pad = 0.4 * size, x = 0.6 * size, y = 0.6 * size;
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.55);
  cairo_rectangle(cr, x, y, ext.x_advance + 2 * pad, size * 1.25 + 2 * pad);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_move_to(cr, x + pad, y + pad + size);
  cairo_show_text(cr, text);
  canvas.finish();
}

}  // namespace cmasim::render
