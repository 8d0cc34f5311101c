// Depth casts (cmasim/perception/depth_caster.hpp) at the Kinect V1's sizes, per frame: the IR
// camera, 640 x 480, and its projector, 768 x 480 (wide enough to cover what the camera sees
// from 0.8 m), 0.075 m along the camera's x. The projector's pose is turned about y_C by a
// sub-pixel angle every frame, as the simulated sensor does to keep its pixel grid from locking
// to the camera's, so its cached background never applies: that is its worst case.
//
// Each benchmark casts frame after frame of made-up motion at 30 Hz (the caster's cost does not
// depend on the physics) and reports, besides the mean (the time column: camera + projector),
// counters in milliseconds: cam_p50, cam_p95 (camera cast), proj_p50, proj_p95 (projector cast),
// pair_p50, pair_p95 (both, one frame). The issue's budget is 20 ms p95 a frame for the two
// renders, noise, slicing and blobs; a 30 Hz sensor at 10x real time leaves about 3 ms a frame.
//  - DefaultWorld: the embedded default world (24 x 18 x 10 m room, 20 obstacles, 5 drones), the
//    Kinect 2.10 m above the floor at the room's centre looking straight down;
//  - DefaultWorldOverview: the same world seen from a corner, every body in view (a worst case);
//  - PaperField: the paper's 2.40 x 1.80 m field under the Kinect at 2.10 m, 12 static 5 x 5 x 16
//    cm boxes and a 10 cm vehicle cylinder that moves;
//  - Field30: the same field with 30 moving obstacles (spheres, boxes, cylinders of 5-30 cm,
//    tumbling) and two mesh drones.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cmasim/perception/depth_caster.hpp"
#include "cmasim/spec/world_loader.hpp"
#include "test_scenes.hpp"

namespace {

using namespace cmasim;
using perception::DepthCaster;
using perception::pinhole::Intrinsics;

constexpr double kBaseline = 0.075;  // camera to projector, along x_C [m]

// A world from YAML text, or the embedded default world for empty text; aborts if it is bad.
std::unique_ptr<const WorldSpec> load(std::string_view name, std::string_view text) {
  Diagnostics diag;
  auto s = text.empty()
               ? load_default_world({}, diag)
               : load_world_text(text, std::string(name), default_world_base_dir(), {}, diag);
  if (!s) {
    diag.print(std::cerr);
    std::abort();
  }
  return s;
}

const WorldSpec& default_world() {
  static const auto w = load("", "");
  return *w;
}

const char* const kField30 = R"(
name: field30
seed: 3
duration: 10
arena: {size: [2.4, 1.8, 2.5]}
obstacles:
  - {random: {count: 10, shape: sphere, radius: [0.05, 0.15], speed: [0.3, 1.0], region: [[0, 0, 0], [2.4, 1.8, 1.0]]}}
  - {random: {count: 10, shape: box, size: [0.1, 0.3], speed: [0.3, 1.0], region: [[0, 0, 0], [2.4, 1.8, 1.0]]}}
  - {random: {count: 10, shape: cylinder, radius: [0.05, 0.12], height: [0.1, 0.5], speed: [0.3, 1.0], region: [[0, 0, 0], [2.4, 1.8, 1.0]]}}
communities:
  - {name: a, model: crazyflie2, count: 2, start: [0.4, 0.4, 1.2], spacing: 0.5, goal: [1.6, 1.2, 1.2]}
)";

// The paper's set-up (its Section 2.5): a 4 x 3 grid of static 5 x 5 cm obstacles 16 cm tall, and
// the vehicle, a 10 cm cylinder of 2.5 cm radius, moving.
std::string paper_field_yaml() {
  std::string y =
      "name: paper_field\nseed: 1\nduration: 10\narena: {size: [2.4, 1.8, 2.5]}\nobstacles:\n";
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      y += "  - {shape: box, size: [0.05, 0.05, 0.16], position: [" +
           std::to_string(0.4 + 0.5 * i) + ", " + std::to_string(0.3 + 0.6 * j) +
           ", 0.08], mass: 0}\n";
    }
  }
  y += "  - {shape: cylinder, radius: 0.025, height: 0.10, position: [0.2, 0.2, 0.05], "
       "velocity: [0.2, 0.1, 0]}\n";
  return y;
}

Intrinsics kinect(int width) {
  // 575.8157 px, principal point (319.5, 239.5) in the integer-centre convention; the projector
  // image is wider, its principal point at its centre.
  return perception::pinhole::from_integer_centre_convention(575.8157, 575.8157, 0.5 * width - 0.5,
                                                             239.5, width, 480);
}

// Straight-line motion at the spec velocities for t seconds, folded back into the arena, and a
// slow tumble; static obstacles stay. Drones drift across the arena, tilted.
void move(const WorldSpec& w, SimState& s, double t) {
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const ObstacleSpec& o = w.obstacles[i];
    if (o.mass == 0.0) continue;
    for (int a = 0; a < 3; ++a) {
      const double lo = o.geometry.bounding_radius, hi = w.arena.size[a] - lo;
      const double span = std::max(hi - lo, 1e-6);
      double x = std::fmod(o.p_WO[a] - lo + o.v_WO_W[a] * t, 2 * span);
      if (x < 0) x += 2 * span;
      s.obstacles[i].p_WO[a] = lo + (x > span ? 2 * span - x : x);
    }
    s.obstacles[i].q_WO =
        Quat(Eigen::AngleAxisd(0.7 * t + static_cast<double>(i), Vec3(0.3, 1, 0.2).normalized()));
  }
  for (std::size_t i = 0; i < s.drones.size(); ++i) {
    const Vec3 span = w.arena.size - Vec3::Constant(0.4);
    Vec3 p = w.drones[i].start_W + 0.3 * t * Vec3(1.0, 0.7, 0.0);
    for (int a = 0; a < 2; ++a) p[a] = 0.2 + std::fmod(std::max(p[a] - 0.2, 0.0), span[a]);
    s.drones[i].p_WB = p;
    s.drones[i].q_WB =
        Quat(Eigen::AngleAxisd(0.1 + 0.05 * std::sin(t), Vec3(1, 0.4, 0).normalized()));
  }
}

Eigen::Isometry3d down_from(const Vec3& eye) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Vec3::UnitX();
  T.linear().col(1) = -Vec3::UnitY();
  T.linear().col(2) = -Vec3::UnitZ();
  T.translation() = eye;
  return T;
}

Eigen::Isometry3d at(const Vec3& eye, const Vec3& target) {
  const Vec3 f = (target - eye).normalized();
  const Vec3 s = f.cross(Vec3::UnitZ()).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = s;
  T.linear().col(1) = f.cross(s);
  T.linear().col(2) = f;
  T.translation() = eye;
  return T;
}

// The projector: the camera moved by the baseline along x_C, turned about y_C so that its pattern
// shifts by `shift_px` pixels.
Eigen::Isometry3d projector(const Eigen::Isometry3d& T_WC, double shift_px) {
  Eigen::Isometry3d T = T_WC;
  T.translation() += kBaseline * T_WC.linear().col(0);
  T.linear() =
      T.linear() * Eigen::AngleAxisd(std::atan(shift_px / 575.8157), Vec3::UnitY()).matrix();
  return T;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

void run(benchmark::State& st, const WorldSpec& w, const Eigen::Isometry3d& T_WC) {
  DepthCaster cam(w, kinect(640)), proj(w, kinect(768));
  std::vector<float> z_cam(cam.pixel_count()), z_proj(proj.pixel_count());
  SimState s = render::test::initial_state(w);
  std::vector<double> ms_cam, ms_proj, ms_pair;
  for (auto* v : {&ms_cam, &ms_proj, &ms_pair}) v->reserve(1 << 16);
  long frame = 0;
  using clock = std::chrono::steady_clock;
  for (auto _ : st) {
    move(w, s, static_cast<double>(frame) / 30.0);
    // A deterministic stand-in for the sensor's random shift in [-0.5, 0.5) px.
    const double shift = std::fmod(0.6180339887 * static_cast<double>(frame), 1.0) - 0.5;
    const Eigen::Isometry3d T_WP = projector(T_WC, shift);
    const auto t0 = clock::now();
    cam.cast(s, T_WC, z_cam);
    const auto t1 = clock::now();
    proj.cast(s, T_WP, z_proj);
    const auto t2 = clock::now();
    const double a = std::chrono::duration<double>(t1 - t0).count();
    const double b = std::chrono::duration<double>(t2 - t1).count();
    st.SetIterationTime(a + b);
    if (ms_pair.size() < ms_pair.capacity()) {
      ms_cam.push_back(1e3 * a);
      ms_proj.push_back(1e3 * b);
      ms_pair.push_back(1e3 * (a + b));
    }
    benchmark::DoNotOptimize(z_cam[z_cam.size() / 2]);
    benchmark::DoNotOptimize(z_proj[z_proj.size() / 2]);
    ++frame;
  }
  st.counters["cam_p50"] = percentile(ms_cam, 0.50);
  st.counters["cam_p95"] = percentile(ms_cam, 0.95);
  st.counters["proj_p50"] = percentile(ms_proj, 0.50);
  st.counters["proj_p95"] = percentile(ms_proj, 0.95);
  st.counters["pair_p50"] = percentile(ms_pair, 0.50);
  st.counters["pair_p95"] = percentile(ms_pair, 0.95);
  long near = 0;  // camera pixels nearer than the floor: something is in view
  const float floor_z =
      static_cast<float>(-T_WC.linear().col(2).z() > 0.99 ? T_WC.translation().z() : 1e9);
  for (float v : z_cam) near += v > 0.0f && v < floor_z - 1e-3f;
  st.counters["cam_px_above_floor"] = static_cast<double>(near);
}

void BM_DefaultWorld(benchmark::State& st) {
  run(st, default_world(), down_from(Vec3(12.0, 9.0, 2.1)));
}
void BM_DefaultWorldOverview(benchmark::State& st) {
  run(st, default_world(), at(Vec3(1, 1, 6), Vec3(12, 9, 4)));
}
void BM_PaperField(benchmark::State& st) {
  static const auto w = load("<bench>/paper_field.yaml", paper_field_yaml());
  run(st, *w, down_from(Vec3(1.2, 0.9, 2.1)));
}
void BM_Field30(benchmark::State& st) {
  static const auto w = load("<bench>/field30.yaml", kField30);
  run(st, *w, down_from(Vec3(1.2, 0.9, 2.1)));
}

BENCHMARK(BM_DefaultWorld)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK(BM_DefaultWorldOverview)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK(BM_PaperField)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK(BM_Field30)->Unit(benchmark::kMillisecond)->UseManualTime();

}  // namespace
