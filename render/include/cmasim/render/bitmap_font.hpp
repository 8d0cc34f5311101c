#pragma once
// A tiny built-in 5x7 bitmap font for labels: printable ASCII (' ' .. '~'), monospaced. Other
// characters draw as a box.
#include <array>
#include <cstdint>
#include <string_view>

#include "cmasim/render/image.hpp"

namespace cmasim::render {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6;  // glyph width + 1 column of spacing

// Width in pixels of `text` drawn at `scale`.
int text_width(std::string_view text, int scale);
// Draws `text` with its top-left corner at (x, y); pixels outside the image are skipped.
void draw_text(RgbaImage& image, int x, int y, std::string_view text,
               const std::array<std::uint8_t, 4>& rgba, int scale = 1);

}  // namespace cmasim::render
