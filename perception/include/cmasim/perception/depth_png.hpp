#pragma once
// Depth frames as 16-bit greyscale PNG: millimetres, 0 = no return (the format of the Kinect's
// OpenNI/ROS depth images, "16UC1" in mm), and their 8-bit false-colour previews.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"

namespace cmasim::perception {

// Metres to millimetres, rounded; 0 stays 0; clamped to 65535.
void depth_to_mm(std::span<const float> z_m, std::span<std::uint16_t> mm);
// Encodes a 16-bit PNG into `out` (reused; no allocation once it is large enough).
void encode_png16(int width, int height, const std::uint16_t* mm, std::vector<std::uint8_t>& out);
// Written atomically into `dir` (a temporary name renamed when complete, no link followed).
void write_png16(const OutputDir& dir, const std::string& name, int width, int height,
                 const std::uint16_t* mm, std::vector<std::uint8_t>& buffer);
// The viewable preview of a depth frame (an ordinary viewer shows 16-bit millimetres as black):
// 8-bit RGB, false colour over [near_m, far_m] with the Turbo map, near red, far blue, no
// return (0) black. `rgb` holds 3 bytes a pixel.
void depth_preview_rgb(std::span<const std::uint16_t> mm, double near_m, double far_m,
                       std::span<std::uint8_t> rgb);
// depth_preview_rgb, encoded and written atomically into `dir` (`rgb`, `buffer`: reused scratch).
void write_depth_preview(const OutputDir& dir, const std::string& name, int width, int height,
                         const std::uint16_t* mm, double near_m, double far_m,
                         std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>& buffer);
// Reads one back (tests, tools). Throws std::runtime_error.
std::vector<std::uint16_t> read_png16(const std::string& path, int& width, int& height);

}  // namespace cmasim::perception
