#include "cmasim/perception/depth_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cmasim::perception {
namespace {

// Depth-test tolerance of the shadow test: the projector samples its nearest pixel, a slightly
// different surface point; a surface farther than this behind the projector's sample is occluded.
double shadow_tolerance(double z) {
  return 0.01 + 0.01 * z;
}

}  // namespace

DepthSensor::DepthSensor(const WorldSpec& spec, int sensor_index)
    : sensor_(spec.sensors.at(static_cast<std::size_t>(sensor_index))),
      k_(kinect_v1_intrinsics()),
      k_projector_(kinect_v1_projector_intrinsics()),
      T_WC_(sensor_pose_WC(sensor_)),
      T_WP_(perception::projector_pose_WP(sensor_)),
      noise_(kinect_v1::kDisparityC, kinect_v1::kDisparitySigma, device_phase(sensor_.seed)) {
  camera_renderer_ = make_depth_renderer(spec, k_);
  if (sensor_.shadows) {
    projector_renderer_ = make_depth_renderer(spec, k_projector_);
    projector_depth_.resize(static_cast<std::size_t>(k_projector_.width) *
                            static_cast<std::size_t>(k_projector_.height));
  }
  const std::size_t n = static_cast<std::size_t>(k_.width) * static_cast<std::size_t>(k_.height);
  scratch_.resize(n);
  // One frame of the world as loaded from each renderer, so that they size their buffers now
  // and the first capture of a run allocates nothing either.
  const SimState as_loaded;
  camera_renderer_->render(as_loaded, T_WC_, scratch_);
  if (projector_renderer_) projector_renderer_->render(as_loaded, T_WP_, projector_depth_);
  // The empty arena by ray casting from inside: the first wall each pixel's ray leaves through.
  background_.resize(n);
  const Eigen::Matrix3d R = T_WC_.linear();
  const Vec3 e = T_WC_.translation();
  for (int y = 0; y < k_.height; ++y) {
    for (int x = 0; x < k_.width; ++x) {
      const Vec3 d_C((x + 0.5 - k_.cx) / k_.fx, (y + 0.5 - k_.cy) / k_.fy, 1.0);
      const Vec3 d_W = R * d_C;
      double t = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (d_W[a] > 1e-12) t = std::min(t, (spec.arena.size[a] - e[a]) / d_W[a]);
        if (d_W[a] < -1e-12) t = std::min(t, (0.0 - e[a]) / d_W[a]);
      }
      background_[static_cast<std::size_t>(y) * k_.width + x] =
          std::isfinite(t) && t > 0 ? static_cast<float>(t) : 0.0f;  // t is the Z-depth
    }
  }
}

DepthSensor::~DepthSensor() = default;

void DepthSensor::capture(const SimState& state, std::int64_t frame_index, DepthFrame& out) {
  out.index = frame_index;
  out.t = state.t;
  out.resize(k_.width, k_.height);  // no allocation once sized
  camera_renderer_->render(state, T_WC_, out.z_m);
  std::vector<float>& z = out.z_m;
  Xoshiro256 rng = frame_stream(sensor_.seed, static_cast<std::uint64_t>(frame_index));
  if (sensor_.shadows) {
    // The projector's pattern is continuous, its depth image is not: turned by a random
    // sub-pixel angle each frame (about y_C, so the pattern shifts by U(-0.5, 0.5) px), its
    // pixel grid takes no fixed phase against the camera's and its edges do not bias the shadows.
    const double shift_px = rng.uniform01() - 0.5;
    Eigen::Isometry3d T_WP = T_WP_;
    T_WP.linear() =
        T_WP.linear() * Eigen::AngleAxisd(std::atan(shift_px / k_.fx), Vec3::UnitY()).matrix();
    projector_renderer_->render(state, T_WP, projector_depth_);
    apply_shadows(z, projector_depth_, T_WP);
  }
  if (sensor_.edge_fattening_px > 0)
    fatten_edges(z, k_.width, k_.height, sensor_.edge_fattening_px, scratch_);
  if (sensor_.lateral_jitter_px > 0.0) {
    scratch_ = z;  // same size: no allocation
    const float s = static_cast<float>(sensor_.lateral_jitter_px);
    for (int y = 0; y < k_.height; ++y) {
      for (int x = 0; x < k_.width; ++x) {
        const std::uint64_t r = rng.next();
        const int dx = static_cast<int>(std::lround(s * normal_(static_cast<std::uint32_t>(r))));
        const int dy =
            static_cast<int>(std::lround(s * normal_(static_cast<std::uint32_t>(r >> 32))));
        const int sx = std::clamp(x + dx, 0, k_.width - 1),
                  sy = std::clamp(y + dy, 0, k_.height - 1);
        z[static_cast<std::size_t>(y) * k_.width + x] =
            scratch_[static_cast<std::size_t>(sy) * k_.width + sx];
      }
    }
  }
  if (sensor_.noise == SensorNoise::Realistic) apply_noise(z, rng);
  apply_range(z);
}

void DepthSensor::apply_shadows(std::vector<float>& z, const std::vector<float>& pz) const {
  apply_shadows(z, pz, T_WP_);
}

void DepthSensor::apply_shadows(std::vector<float>& z, const std::vector<float>& pz,
                                const Eigen::Isometry3d& T_WP) const {
  // Camera pixel centre (u, v) at depth Z is the point p_C = Z ((u - cx)/fx, (v - cy)/fy, 1);
  // the projector sees it at p_P = T_PC p_C, pixel (cx_p + fx x_P / z_P, cy + fy y_P / z_P).
  // It is lit if the projector's depth there is not nearer than z_P by the tolerance.
  const Eigen::Isometry3d T_PC = T_WP.inverse() * T_WC_;
  const Eigen::Matrix3d R = T_PC.linear();
  const Vec3 t = T_PC.translation();
  const int wp = k_projector_.width, hp = k_projector_.height;
  for (int y = 0; y < k_.height; ++y) {
    float* row = z.data() + static_cast<std::size_t>(y) * k_.width;
    const double ry = (y + 0.5 - k_.cy) / k_.fy;
    for (int x = 0; x < k_.width; ++x) {
      const double zc = row[x];
      if (zc <= 0.0) continue;
      const Vec3 ray((x + 0.5 - k_.cx) / k_.fx, ry, 1.0);
      const Vec3 p = R * (zc * ray) + t;
      const double up = k_projector_.cx + k_projector_.fx * p.x() / p.z();
      const double vp = k_projector_.cy + k_projector_.fy * p.y() / p.z();
      const int xp = static_cast<int>(std::floor(up)), yp = static_cast<int>(std::floor(vp));
      if (p.z() <= 0.0 || xp < 0 || xp >= wp || yp < 0 || yp >= hp) {
        row[x] = 0.0f;  // outside the projector's pattern
        continue;
      }
      const double zp = pz[static_cast<std::size_t>(yp) * wp + xp];
      if (zp <= 0.0 || zp < p.z() - shadow_tolerance(p.z())) row[x] = 0.0f;
    }
  }
}

void DepthSensor::fatten_edges(std::vector<float>& z, int w, int h, int r,
                               std::vector<float>& scratch) {
  // A min filter over a (2r+1)^2 square that ignores "no return": a near surface spreads r px
  // into farther ones and into holes, as the device's correlation window does. Separable.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  auto value = [](float v) { return v > 0.0f ? v : kInf; };
  for (int y = 0; y < h; ++y) {
    const float* src = z.data() + static_cast<std::size_t>(y) * w;
    float* dst = scratch.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      float m = kInf;
      for (int d = std::max(0, x - r); d <= std::min(w - 1, x + r); ++d)
        m = std::min(m, value(src[d]));
      dst[x] = m;
    }
  }
  for (int y = 0; y < h; ++y) {
    float* dst = z.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      float m = kInf;
      for (int d = std::max(0, y - r); d <= std::min(h - 1, y + r); ++d)
        m = std::min(m, scratch[static_cast<std::size_t>(d) * w + x]);
      dst[x] = m == kInf ? 0.0f : m;
    }
  }
}

void DepthSensor::apply_noise(std::vector<float>& z, Xoshiro256& rng) const {
  const std::size_t n = z.size();
  for (std::size_t i = 0; i < n; i += 2) {
    const std::uint64_t r = rng.next();
    if (z[i] > 0.0f)
      z[i] = static_cast<float>(noise_.measure(z[i], normal_(static_cast<std::uint32_t>(r))));
    if (i + 1 < n && z[i + 1] > 0.0f)
      z[i + 1] = static_cast<float>(
          noise_.measure(z[i + 1], normal_(static_cast<std::uint32_t>(r >> 32))));
  }
}

void DepthSensor::apply_range(std::vector<float>& z) const {
  for (float& v : z) {
    if (v < kinect_v1::kRangeMinM || v > kinect_v1::kRangeMaxM) v = 0.0f;
  }
}

}  // namespace cmasim::perception
