#include "cmasim/perception/figure12.hpp"

#include <algorithm>
#include <cmath>

#include "cmasim/perception/blob_detector.hpp"
#include "cmasim/perception/depth_sensor.hpp"
#include "cmasim/perception/paper_setup.hpp"

namespace cmasim::perception {

double figure12_exact(double X, double Y, double s, double zt, double ze) {
  const double k2 = 1.0 - zt * zt / (ze * ze);
  return 1.0 + (std::max(std::abs(X) - 0.5 * s, 0.0) + std::max(std::abs(Y) - 0.5 * s, 0.0)) * k2 /
                   (2.0 * s);
}

double figure12_issue_form(double X, double Y, double s, double zt, double ze) {
  return 1.0 + (std::abs(X) + std::abs(Y)) / (2.0 * s) * (1.0 - zt * zt / (ze * ze));
}

std::vector<Figure12Cell> figure12(const Figure12Options& o) {
  using namespace paper;
  const double s = kObstacleSide;
  const double zt = kCameraHeight - kObstacleHeight, ze = kObstacleSliceFar;
  // One world whose single obstacle is moved: the renderer draws it where SimState says.
  Setup setup;
  setup.obstacles_xy = {Eigen::Vector2d(0.5 * kFieldX, 0.5 * kFieldY)};
  setup.noise = SensorNoise::Ideal;
  setup.shadows = false;
  setup.edge_fattening_px = o.paper_like ? o.edge_fattening_px : 0;
  const WorldSpec w = make_world(setup);
  DepthSensor sensor(w, 0);
  BlobDetector detector(sensor.spec(), sensor.intrinsics(), sensor.pose_WC(), sensor.background());
  if (o.paper_like) detector.set_area_depth(AreaDepth::Fixed, kCameraHeight);
  const Intrinsics k = sensor.intrinsics();
  const Eigen::Isometry3d T_CW = sensor.pose_WC().inverse();
  SimState st;
  st.obstacles.push_back({w.obstacles[0].p_WO, Quat::Identity(), Vec3::Zero(), Vec3::Zero()});
  DepthFrame frame;
  const int nx = static_cast<int>(std::floor(kFieldX / o.cell + 1e-9));
  const int ny = static_cast<int>(std::floor(kFieldY / o.cell + 1e-9));
  const double footprint = zt / k.fx;  // one pixel on the obstacle top [m]
  std::vector<Figure12Cell> cells;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      Figure12Cell c;
      c.x = (i + 0.5) * o.cell;
      c.y = (j + 0.5) * o.cell;
      const Vec3 centre_C = T_CW * Vec3(c.x, c.y, 0.0);
      c.X = centre_C.x();
      c.Y = centre_C.y();
      // In view: every corner of the top face and of the slice's far edge projects inside.
      c.in_view = true;
      for (int q = 0; q < 8; ++q) {
        const double hz = (q & 4) ? kObstacleHeight : kCameraHeight - ze;
        const Vec3 p_C =
            T_CW * Vec3(c.x + ((q & 1) ? 0.5 : -0.5) * s, c.y + ((q & 2) ? 0.5 : -0.5) * s, hz);
        const double u = k.cx + k.fx * p_C.x() / p_C.z(), v = k.cy + k.fy * p_C.y() / p_C.z();
        if (u < 1.0 || u > k.width - 1.0 || v < 1.0 || v > k.height - 1.0) c.in_view = false;
      }
      c.analytic = figure12_exact(c.X, c.Y, s, zt, ze);
      c.issue_form = figure12_issue_form(c.X, c.Y, s, zt, ze);
      double sum = 0.0;
      int found = 0;
      for (int a = 0; a < o.subpixel; ++a) {
        for (int b = 0; b < o.subpixel; ++b) {
          const double dx = (a + 0.5) / o.subpixel * footprint,
                       dy = (b + 0.5) / o.subpixel * footprint;
          st.obstacles[0].p_WO = Vec3(c.x + dx, c.y + dy, 0.5 * kObstacleHeight);
          sensor.capture(st, 0, frame);
          const auto blobs = detector.detect(frame.z_m, {});
          double best = 0.0;
          for (const Blob& bl : blobs)
            if (bl.cls == BlobClass::Obstacle) best = std::max(best, bl.area_m2);
          if (best > 0.0) {
            sum += best / (s * s);
            ++found;
          }
        }
      }
      c.detected = found == o.subpixel * o.subpixel;
      c.ratio = found > 0 ? sum / found : 0.0;
      cells.push_back(c);
    }
  }
  return cells;
}

}  // namespace cmasim::perception
