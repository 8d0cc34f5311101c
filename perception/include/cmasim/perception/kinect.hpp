#pragma once
// The Kinect V1 depth camera as cmasim simulates it: intrinsics, range, structured-light
// constants, and its pose. Everything a depth pixel means is defined here once.
//
// Pixel conventions: continuous, pixel (i, j) covers [i, i+1) x [j, j+1); the camera model and
// the one conversion from the pixel-centre convention of OpenNI/ROS/OpenCV
// (pinhole::from_integer_centre_convention: the published principal point (319.5, 239.5) is
// (320.0, 240.0) here) are in pinhole.hpp, shared with the depth caster.
//
// Frames: W world (z up); C the optical frame (x right, y down, z along the optical axis, as
// OpenCV/ROS); P the IR projector's frame, C translated by +baseline along x_C.
#include <Eigen/Geometry>

#include "cmasim/perception/pinhole.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

using pinhole::back_project;
using pinhole::Intrinsics;
using pinhole::PixelPoint;
using pinhole::project;

namespace kinect_v1 {
inline constexpr int kWidth = 640;
inline constexpr int kHeight = 480;
inline constexpr double kFocalPx = 575.8157;  // fx = fy (OpenNI / ROS openni defaults)
// Principal point as published, pixel-centre convention.
inline constexpr double kCxPixelCentre = 319.5;
inline constexpr double kCyPixelCentre = 239.5;
inline constexpr double kBaselineM = 0.075;  // IR projector to IR camera, along +x_C [m]
// Disparity is measured in 1/8 pixel: k = C / Z with C = 8 fx b [m].
inline constexpr double kDisparityC = 8.0 * kFocalPx * kBaselineM;  // 345.489 m
// Disparity noise before quantisation [1/8 px] (Khoshelham & Oude Elberink 2012 fit: with the
// integer quantisation added, sigma_Z = 1.425e-3 Z^2).
inline constexpr double kDisparitySigma = 0.41;
inline constexpr double kRangeMinM = 0.8;  // nearer or farther reads 0 (no return)
inline constexpr double kRangeMaxM = 4.0;
// The projector's render is wider than the camera's so that every point the camera can see
// within range falls inside it (the offset is at most fx b / 0.8 m = 54 px).
inline constexpr int kProjectorWidth = 768;
}  // namespace kinect_v1

Intrinsics kinect_v1_intrinsics();

// Pose of C in W: z_C along look_at - position; x_C = z_C x up normalised, y_C = z_C x x_C.
// The up vector is z_W unless the sensor looks (nearly) straight down or up (|z| of the viewing
// direction > 0.99), then y_W: looking down, x_C = +x_W and y_C = -y_W. (The renderer's
// cameras, render/camera.cpp, follow the same rule for the same up vector.)
Eigen::Isometry3d sensor_pose_WC(const SensorSpec& s);
// Pose of the IR projector P in W: C translated by +baseline along x_C, the same orientation.
Eigen::Isometry3d projector_pose_WP(const SensorSpec& s);
// The projector's pinhole: as wide as kProjectorWidth, principal point at its image centre.
Intrinsics kinect_v1_projector_intrinsics();

}  // namespace cmasim::perception
