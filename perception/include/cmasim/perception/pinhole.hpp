#pragma once
// The pinhole camera model of the depth sensors, and the one place its conventions are written.
//
// Optical frame C (OpenCV/ROS): x right, y down, z forward along the optical axis. A camera's
// pose is T_WC (C in the world W); a point p_C = T_WC^-1 p_W.
//
// Pixel coordinates are continuous, x (u) right, y (v) down from the image's top-left corner:
// pixel (i, j) covers [i, i+1) x [j, j+1) and its centre is (i + 0.5, j + 0.5). This is the
// convention of OpenGL and of cmasim's renderer. OpenNI, ROS (sensor_msgs/CameraInfo) and OpenCV
// put pixel i's centre at integer i instead, so a principal point published there as (c_x, c_y)
// is (c_x + 0.5, c_y + 0.5) here: the Kinect V1's (319.5, 239.5) is (320.0, 240.0).
// from_integer_centre_convention() does that conversion; nothing else in cmasim adds 0.5.
//
// Projection: u = cx + fx X/Z, v = cy + fy Y/Z for p_C = (X, Y, Z), Z > 0; Z is the Z-depth
// (distance along z_C, not along the ray), which is what a Kinect reports.
//
// The names live in their own namespace, perception::pinhole, so that this header can be
// included beside other perception headers that declare a camera model of their own. Intrinsics
// is an aggregate of six fields (fx, fy, cx, cy, width, height, in that order): any other
// struct with the same fields converts as pinhole::Intrinsics{k.fx, k.fy, k.cx, k.cy, k.width,
// k.height}.
#include <Eigen/Core>

namespace cmasim::perception::pinhole {

struct Intrinsics {
  double fx = 0.0, fy = 0.0;  // focal lengths [px]
  double cx = 0.0, cy = 0.0;  // principal point [px], continuous convention (see above)
  int width = 0, height = 0;  // image size [px]
};

// Intrinsics from values published in the integer-pixel-centre convention (OpenNI, ROS, OpenCV).
inline Intrinsics from_integer_centre_convention(double fx, double fy, double cx, double cy,
                                                 int width, int height) {
  return Intrinsics{fx, fy, cx + 0.5, cy + 0.5, width, height};
}

struct PixelPoint {
  double u = 0.0, v = 0.0;  // continuous pixel coordinates [px]
};

// Where p_C lands in the image (p_C.z() must be > 0; no check: the caller knows its points).
inline PixelPoint project(const Intrinsics& k, const Eigen::Vector3d& p_C) {
  return {k.cx + k.fx * p_C.x() / p_C.z(), k.cy + k.fy * p_C.y() / p_C.z()};
}

// The point in C at Z-depth z [m] on the ray through (u, v): X = Z (u - cx)/fx, Y = Z (v - cy)/fy.
inline Eigen::Vector3d back_project(const Intrinsics& k, double u, double v, double z) {
  return {z * (u - k.cx) / k.fx, z * (v - k.cy) / k.fy, z};
}

// The ray through (u, v) scaled to unit Z: the point at Z-depth z is z * ray_C(k, u, v).
inline Eigen::Vector3d ray_C(const Intrinsics& k, double u, double v) {
  return back_project(k, u, v, 1.0);
}

// The centre of pixel (i, j): (i + 0.5, j + 0.5).
inline PixelPoint pixel_centre(int i, int j) {
  return {i + 0.5, j + 0.5};
}

}  // namespace cmasim::perception::pinhole
