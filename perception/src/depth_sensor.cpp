#include "cmasim/perception/depth_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vector_clones.hpp"

namespace cmasim::perception {
namespace {

// Depth-test tolerance of the shadow test: the projector samples its nearest pixel, a slightly
// different surface point; a surface farther than this behind the projector's sample is occluded.
// apply_noise: the table of levels (disparities up to kNoiseLevels, depths down to 4.2 cm) and
// the block of pixels it works on at a time (even).
constexpr int kNoiseLevels = 8192;
constexpr std::size_t kNoiseBlock = 1024;

double shadow_tolerance(double z) {
  return 0.01 + 0.01 * z;
}

// apply_noise's levels: for depth z[i] > 0 and deviate n[i], the index i of the quantised
// disparity floor(C / z + sigma n - phi + 0.5) if it is in [0, kLevels), else -1. Branch-free.
struct NoiseLevels {
  double C, sigma, phase;
};

CMASIM_VECTOR_CLONES void level_index(const NoiseLevels& s, const float* z, const float* n, int m,
                                      int* index) {
  const NoiseLevels c = s;
  for (int i = 0; i < m; ++i) {
    const double d = c.C / z[i] + c.sigma * n[i] - c.phase + 0.5;
    index[i] = (d >= 0.0) & (d < kNoiseLevels) ? static_cast<int>(d) : -1;
  }
}

// apply_shadows' projection of one camera row into the projector.
struct ShadowProjection {
  double r00, r01, r02, r10, r11, r12, r20, r21, r22;  // R_PC
  double t0, t1, t2;                                   // t_PC
  double cxp, cyp, fxp, fyp;                           // the projector's intrinsics
  int wp, hp;                                          // and image size
};

// For each pixel x of a camera row (depths z, column rays rx, row ray ry): the projector pixel
// it falls on (index), or -1 outside the pattern or behind the projector, and the depth the
// projector must see there for it to be lit (zp_min). Branch-free, so that it vectorises; the
// arithmetic is the one of p = R (Z ray) + t, term by term in Eigen's order, so the frames are
// the same bit for bit as through Eigen. floor(u_p) is in [0, w_p) exactly when u_p is (w_p an
// integer), so the bounds are tested on u_p itself and the index is its truncation.
CMASIM_VECTOR_CLONES void project_row(const ShadowProjection& s, const float* z, const double* rx,
                                      double ry, int w, int* index, double* zp_min) {
  const ShadowProjection c = s;  // locals: no aliasing with the outputs
  const double wpd = c.wp, hpd = c.hp;
  for (int x = 0; x < w; ++x) {
    const double zc = z[x];
    const double a = zc * rx[x], b = zc * ry, cz = zc * 1.0;
    const double px = c.r00 * a + c.r01 * b + c.r02 * cz + c.t0;
    const double py = c.r10 * a + c.r11 * b + c.r12 * cz + c.t1;
    const double pz = c.r20 * a + c.r21 * b + c.r22 * cz + c.t2;
    const double u = c.cxp + c.fxp * px / pz, v = c.cyp + c.fyp * py / pz;
    const bool in = (pz > 0.0) & (u >= 0.0) & (u < wpd) & (v >= 0.0) & (v < hpd);
    index[x] = in ? static_cast<int>(v) * c.wp + static_cast<int>(u) : -1;
    zp_min[x] = pz - shadow_tolerance(pz);
  }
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
  level_z_.resize(kNoiseLevels);
  noise_deviates_.resize(kNoiseBlock);
  noise_index_.resize(kNoiseBlock);
  for (int i = 0; i < kNoiseLevels; ++i)
    level_z_[static_cast<std::size_t>(i)] = static_cast<float>(noise_.level_depth(i));
  const std::size_t w = static_cast<std::size_t>(k_.width);
  ray_x_.resize(w);
  for (int x = 0; x < k_.width; ++x)
    ray_x_[static_cast<std::size_t>(x)] = (x + 0.5 - k_.cx) / k_.fx;
  row_index_.resize(w);
  row_z_.resize(w);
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
  //
  // Each row in two passes: the projection (project_row), then the look-up in the projector's
  // image.
  const Eigen::Isometry3d T_PC = T_WP.inverse() * T_WC_;
  const Eigen::Matrix3d R = T_PC.linear();
  const Vec3 t = T_PC.translation();
  ShadowProjection proj;
  proj.r00 = R(0, 0), proj.r01 = R(0, 1), proj.r02 = R(0, 2);
  proj.r10 = R(1, 0), proj.r11 = R(1, 1), proj.r12 = R(1, 2);
  proj.r20 = R(2, 0), proj.r21 = R(2, 1), proj.r22 = R(2, 2);
  proj.t0 = t.x(), proj.t1 = t.y(), proj.t2 = t.z();
  proj.cxp = k_projector_.cx, proj.cyp = k_projector_.cy;
  proj.fxp = k_projector_.fx, proj.fyp = k_projector_.fy;
  proj.wp = k_projector_.width, proj.hp = k_projector_.height;
  const int w = k_.width;
  int* index = row_index_.data();
  double* zp_min = row_z_.data();
  for (int y = 0; y < k_.height; ++y) {
    float* row = z.data() + static_cast<std::size_t>(y) * w;
    project_row(proj, row, ray_x_.data(), (y + 0.5 - k_.cy) / k_.fy, w, index, zp_min);
    for (int x = 0; x < w; ++x) {  // branch-free: shadow edges are not predictable
      const float zc = row[x];
      const int i = index[x];
      const double zp = pz[static_cast<std::size_t>(std::max(i, 0))];
      const bool lit = (i >= 0) & (zp > 0.0) & !(zp < zp_min[x]);
      row[x] = (zc <= 0.0f) | lit ? zc : 0.0f;  // no return stays; outside the pattern reads 0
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
  // DisparityNoise::measure, with its last division read from a table: floor(k - phi + 0.5) is
  // the level's index i (its truncation, for a non-negative argument), and level_z_[i] holds
  // float(C / (i + phi)), computed by measure itself, so the frames are the same bit for bit.
  // Levels beyond the table (nearer than C / kLevels, 4.2 cm) go through measure().
  // In blocks of kNoiseBlock pixels (even, so each 64-bit draw serves a pixel pair as before):
  // the deviates, the levels (level_index, vectorised), then the look-ups.
  const NoiseLevels c{noise_.C(), noise_.sigma(), noise_.phase()};
  const float* level = level_z_.data();
  float* dev = noise_deviates_.data();
  int* index = noise_index_.data();
  const std::size_t n = z.size();
  Xoshiro256 g = rng;  // a local: its state stays in registers
  for (std::size_t b = 0; b < n; b += kNoiseBlock) {
    float* p = z.data() + b;
    const std::size_t m = std::min<std::size_t>(kNoiseBlock, n - b);
    for (std::size_t i = 0; i < m; i += 2) {
      const std::uint64_t r = g.next();
      dev[i] = normal_(static_cast<std::uint32_t>(r));
      if (i + 1 < m) dev[i + 1] = normal_(static_cast<std::uint32_t>(r >> 32));
    }
    level_index(c, p, dev, static_cast<int>(m), index);
    for (std::size_t i = 0; i < m; ++i) {
      if (!(p[i] > 0.0f)) continue;  // no return
      p[i] = index[i] >= 0 ? level[index[i]] : static_cast<float>(noise_.measure(p[i], dev[i]));
    }
  }
  rng = g;
}

void DepthSensor::apply_range(std::vector<float>& z) const {
  // A select rather than a branch, so that the loop vectorises; the same test.
  const float lo = static_cast<float>(kinect_v1::kRangeMinM),
              hi = static_cast<float>(kinect_v1::kRangeMaxM);
  for (float& v : z) v = (v < lo || v > hi) ? 0.0f : v;
}

}  // namespace cmasim::perception
