// perception_bench: targets of issue 12, measured in Release by `make bench`.
//  1. One 640 x 480 frame: camera render, projector render, noise, slicing and blobs together,
//     p95 <= 20 ms (300 frames of the paper's field with 4 obstacles and the vehicle, realistic
//     noise, shadows on).
//     Then the frame's stages one by one, medians of 101 (no target): the camera's and the
//     projector's depth casts, shadows, noise, range, slices and blobs.
//  2. The default world with one 30 Hz ceiling sensor (its drones planning on the truth; the
//     sensor's cost is what is measured) keeps >= 10x real time.
// Exit 1 if a target is missed.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "cmasim/perception/blob_detector.hpp"
#include "cmasim/perception/depth_renderer.hpp"
#include "cmasim/perception/depth_sensor.hpp"
#include "cmasim/perception/paper_setup.hpp"
#include "cmasim/perception/perception_system.hpp"
#include "cmasim/recording/run.hpp"
#include "cmasim/spec/world_loader.hpp"

using namespace cmasim;
using namespace cmasim::perception;
using Clock = std::chrono::steady_clock;

namespace {

// The median time of 101 calls of f(i) [ms].
template <class F>
double median_ms(F&& f) {
  std::vector<double> ms;
  for (int i = 0; i < 101; ++i) {
    const auto t0 = Clock::now();
    f(i);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// The stages of DepthSensor::capture and BlobDetector::detect one by one, on the state `st`.
void print_stages(const WorldSpec& w, const SimState& st, DepthSensor& sensor, BlobDetector& det) {
  const Intrinsics k = sensor.intrinsics(), kp = sensor.projector_intrinsics();
  auto camera = make_depth_renderer(w, k);
  auto projector = make_depth_renderer(w, kp);
  std::vector<float> cast(static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height));
  std::vector<float> pz(static_cast<std::size_t>(kp.width) * static_cast<std::size_t>(kp.height));
  std::vector<float> z = cast, in = cast;
  camera->render(st, sensor.pose_WC(), cast);
  const double t_camera = median_ms([&](int) { camera->render(st, sensor.pose_WC(), z); });
  // The projector turns every frame (a tiny angle here), so its background is drawn each time.
  const Eigen::Isometry3d T_WP = sensor.projector_pose_WP();
  const double t_projector = median_ms([&](int i) {
    Eigen::Isometry3d T = T_WP;
    T.linear() = T.linear() * Eigen::AngleAxisd(1e-6 * (i % 2 + 1), Vec3::UnitY()).matrix();
    projector->render(st, T, pz);
  });
  projector->render(st, T_WP, pz);
  // Each stage runs on a copy of its input; the copy's own time is taken off.
  const double t_copy = median_ms([&](int) { z = in; });
  auto stage = [&](const std::vector<float>& input, auto&& apply) {
    in = input;
    const double t = median_ms([&](int i) {
      z = in;
      apply(i);
    });
    return t - t_copy;
  };
  const double t_shadows = stage(cast, [&](int) { sensor.apply_shadows(z, pz, T_WP); });
  const std::vector<float> lit = z;
  const double t_noise = stage(lit, [&](int i) {
    Xoshiro256 rng = frame_stream(1, static_cast<std::uint64_t>(i));
    sensor.apply_noise(z, rng);
  });
  const double t_range = stage(z, [&](int) { sensor.apply_range(z); });
  const double t_blobs = median_ms([&](int) { det.detect(z, {}); });
  std::printf(
      "  stages (medians): camera cast %.3f ms, projector cast %.3f ms, shadows %.3f ms, noise "
      "%.3f ms, range %.3f ms, slices and blobs %.3f ms\n",
      t_camera, t_projector, t_shadows, t_noise, t_range, t_blobs);
}

}  // namespace

int main() {
  bool ok = true;
  {
    paper::Setup s;
    s.noise = SensorNoise::Realistic;
    s.shadows = true;
    s.obstacles_xy = {{0.5, 0.5}, {1.2, 0.9}, {1.9, 1.3}, {0.9, 1.4}};
    s.vehicle = true;
    s.vehicle_xy = {0.3, 0.9};
    const WorldSpec w = paper::make_world(s);
    DepthSensor sensor(w, 0);
    BlobDetector det(sensor.spec(), sensor.intrinsics(), sensor.pose_WC(), sensor.background());
    SimState st;
    for (const ObstacleSpec& o : w.obstacles)
      st.obstacles.push_back({o.p_WO, o.q_WO, Vec3::Zero(), Vec3::Zero()});
    DepthFrame f;
    std::vector<double> ms;
    std::size_t blobs = 0;
    for (int k = 0; k < 320; ++k) {
      const auto t0 = Clock::now();
      sensor.capture(st, k, f);
      blobs += det.detect(f.z_m, {}).size();
      const double dt = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      if (k >= 20) ms.push_back(dt);  // the first frames size buffers and warm caches
    }
    std::sort(ms.begin(), ms.end());
    const double p50 = ms[ms.size() / 2],
                 p95 = ms[static_cast<std::size_t>(0.95 * (ms.size() - 1))];
    std::printf(
        "kinect frame (2 renders + shadows + noise + slices + blobs), 640x480: p50 %.2f ms, "
        "p95 %.2f ms (target <= 20 ms), %.1f blobs/frame\n",
        p50, p95, static_cast<double>(blobs) / 320);
    ok = ok && p95 <= 20.0;
    print_stages(w, st, sensor, det);
  }
  {
    LoadOptions lo;
    Diagnostics diag;
    auto loaded = load_default_world(lo, diag);
    if (!loaded) return 2;
    auto spec = std::make_unique<WorldSpec>(*loaded);
    SensorSpec s;
    s.name = "ceiling";
    s.position_W = Vec3(12, 9, 3.9);  // 4 m range: sees the lower part of the 10 m room
    s.look_at_W = Vec3(12, 9, 0);
    spec->sensors.push_back(s);
    PerceptionOptions po;  // no files
    PerceptionSystem p(*spec, po);
    RunOptions ro;
    ro.observers.push_back(&p);
    ro.obstacle_source = &p;
    const RunResult r = run_world(*spec, ro);
    const double rtf = r.sim_time / r.loop_wall_time;
    std::printf(
        "default world + one 30 Hz sensor: %.1f s simulated, %.2fx real time (target >= 10x), "
        "%lld frames, sensing %.2f s\n",
        r.sim_time, rtf, static_cast<long long>(p.stats().frames), p.sense_wall_s());
    ok = ok && rtf >= 10.0;
  }
  return ok ? 0 : 1;
}
