#pragma once
// Minimal software raster drawing for the paths plot: lines, filled convex polygons, circles.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "cmasim/render/image.hpp"

namespace cmasim::render::raster {

using Color = std::array<std::uint8_t, 4>;

void fill(RgbaImage& img, const Color& c);
void fill_rect(RgbaImage& img, int x0, int y0, int x1, int y1, const Color& c);  // inclusive
// A line of `thickness` pixels (a square brush), endpoints in pixel coordinates.
void line(RgbaImage& img, double x0, double y0, double x1, double y1, const Color& c,
          int thickness = 1);
// Convex hull (monotone chain) of points; result counter-clockwise, no repeated first point.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> pts);
// Fills a polygon (even-odd rule, pixel centres).
void fill_polygon(RgbaImage& img, const std::vector<Eigen::Vector2d>& poly, const Color& c);
void polygon_outline(RgbaImage& img, const std::vector<Eigen::Vector2d>& poly, const Color& c);
void circle(RgbaImage& img, double cx, double cy, double r, const Color& c, int thickness = 1);

}  // namespace cmasim::render::raster
