#pragma once
// Text drawn over rendered frames (Cairo, DejaVu Sans, anti-aliased).
#include "cmasim/render/image.hpp"

namespace cmasim::render {

// "t = 12.40 s" in the top-left corner, white on a translucent dark box, sized to the frame.
void draw_time_stamp(RgbaImage& image, double t_s);

}  // namespace cmasim::render
