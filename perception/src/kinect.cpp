#include "cmasim/perception/kinect.hpp"

#include <cmath>

namespace cmasim::perception {

Intrinsics kinect_v1_intrinsics() {
  return pinhole::from_integer_centre_convention(
      kinect_v1::kFocalPx, kinect_v1::kFocalPx, kinect_v1::kCxPixelCentre,
      kinect_v1::kCyPixelCentre, kinect_v1::kWidth, kinect_v1::kHeight);
}

Intrinsics kinect_v1_projector_intrinsics() {
  Intrinsics k = kinect_v1_intrinsics();
  k.width = kinect_v1::kProjectorWidth;
  k.cx = 0.5 * kinect_v1::kProjectorWidth;
  return k;
}

Eigen::Isometry3d sensor_pose_WC(const SensorSpec& s) {
  const Vec3 f = (s.look_at_W - s.position_W).normalized();
  // Looking (nearly) straight down or up, z_W is a poor up vector: y_W then, so x_C = +x_W.
  const Vec3 up = std::abs(f.z()) > 0.99 ? Vec3::UnitY() : Vec3::UnitZ();
  const Vec3 x = f.cross(up).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = f.cross(x);  // = -(x cross f): image rows run down
  T.linear().col(2) = f;
  T.translation() = s.position_W;
  return T;
}

Eigen::Isometry3d projector_pose_WP(const SensorSpec& s) {
  Eigen::Isometry3d T = sensor_pose_WC(s);
  T.translation() += T.linear().col(0) * kinect_v1::kBaselineM;
  return T;
}

}  // namespace cmasim::perception
