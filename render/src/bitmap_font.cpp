// 5x7 glyphs, one byte a row, bit 4 = leftmost column.
#include "cmasim/render/bitmap_font.hpp"

namespace cmasim::render {
namespace {

using Glyph = std::array<std::uint8_t, kGlyphHeight>;

const Glyph& glyph(char c) {
  static constexpr Glyph kDigits[10] = {
      {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}, {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},
      {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}, {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E},
      {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}, {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},
      {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}, {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},
      {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}, {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}};
  static constexpr Glyph kMinus = {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00};
  static constexpr Glyph kDot = {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C};
  static constexpr Glyph kOpen = {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E};
  static constexpr Glyph kClose = {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E};
  static constexpr Glyph kX = {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11};
  static constexpr Glyph kY = {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E};
  static constexpr Glyph kZ = {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F};
  static constexpr Glyph kM = {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11};
  static constexpr Glyph kS = {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E};
  static constexpr Glyph kT = {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06};
  static constexpr Glyph kSpace = {0, 0, 0, 0, 0, 0, 0};
  static constexpr Glyph kBox = {0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F};
  if (c >= '0' && c <= '9') return kDigits[c - '0'];
  switch (c) {
    case '-':
      return kMinus;
    case '.':
      return kDot;
    case '[':
      return kOpen;
    case ']':
      return kClose;
    case 'x':
      return kX;
    case 'y':
      return kY;
    case 'z':
      return kZ;
    case 'm':
      return kM;
    case 's':
      return kS;
    case 't':
      return kT;
    case ' ':
      return kSpace;
    default:
      return kBox;
  }
}

}  // namespace

int text_width(std::string_view text, int scale) {
  if (text.empty()) return 0;
  return (static_cast<int>(text.size()) * kGlyphAdvance - 1) * scale;
}

void draw_text(RgbaImage& image, int x, int y, std::string_view text,
               const std::array<std::uint8_t, 4>& rgba, int scale) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph& g = glyph(text[i]);
    const int gx = x + static_cast<int>(i) * kGlyphAdvance * scale;
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (((g[row] >> (kGlyphWidth - 1 - col)) & 1) == 0) continue;
        for (int dy = 0; dy < scale; ++dy) {
          for (int dx = 0; dx < scale; ++dx) {
            const int px = gx + col * scale + dx, py = y + row * scale + dy;
            if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
            std::uint8_t* p = image.at(px, py);
            for (int k = 0; k < 4; ++k) p[k] = rgba[k];
          }
        }
      }
    }
  }
}

}  // namespace cmasim::render
