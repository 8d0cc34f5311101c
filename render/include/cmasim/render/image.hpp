#pragma once
// Images as plain memory. Rows are top-down: pixel (x, y) has x to the right, y down, and
// (0, 0) is the top-left pixel, as in PNG files and video frames.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cmasim::render {

struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, rows top-down

  void resize(int w, int h) {
    width = w;
    height = h;
    rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  }
  std::uint8_t* at(int x, int y) {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x) * 4;
  }
  const std::uint8_t* at(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x) * 4;
  }
};

// Z-depth: the distance along the camera's optical axis [m], which is what a Kinect-style depth
// sensor reports. 0 where nothing was hit closer than the far plane ("no return").
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> z_m;  // width * height, rows top-down

  void resize(int w, int h) {
    width = w;
    height = h;
    z_m.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  }
  float at(int x, int y) const {
    return z_m[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x];
  }
};

}  // namespace cmasim::render
