// Render speed of the embedded default world (24 x 18 x 10 m arena, 20 obstacles, 5 drones) at
// 640 x 480. The `fps` counter is frames per wall-clock second. Target: >= 60 fps on 2 cores.
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <cmath>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "cmasim/render/camera.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/renderer.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace {

using namespace cmasim;

const WorldSpec& world() {
  static const std::unique_ptr<const WorldSpec> spec = [] {
    Diagnostics diag;
    auto s = load_world_text(default_world_text(), kDefaultWorldName, CMASIM_SOURCE_ROOT, {}, diag);
    if (!s) {
      diag.print(std::cerr);
      std::abort();
    }
    return s;
  }();
  return *spec;
}

// Drones part-way along their path, obstacles moved, a full trail: a typical mid-run frame.
SimState mid_run_state(const WorldSpec& w, render::Renderer& r) {
  SimState s;
  for (const DroneSpec& d : w.drones) {
    DroneState ds;
    ds.p_WB = d.start_W;
    s.drones.push_back(ds);
  }
  for (const ObstacleSpec& o : w.obstacles) {
    ObstacleState os;
    os.p_WO = o.p_WO;
    os.q_WO = o.q_WO;
    s.obstacles.push_back(os);
  }
  for (int k = 0; k <= 300; ++k) {
    s.t = 0.1 * k;
    const double a = k / 300.0;
    for (std::size_t i = 0; i < s.drones.size(); ++i) {
      s.drones[i].p_WB = (1 - a) * w.drones[i].start_W +
                         a * 0.5 * (w.drones[i].start_W + w.drones[i].goal_W) +
                         Vec3(0, 0.5 * std::sin(0.3 * k), 0);
    }
    r.trails().observe(s);
  }
  return s;
}

void run(benchmark::State& state, render::CameraRef::Kind kind) {
  const WorldSpec& w = world();
  render::Renderer r(w);
  const SimState s = mid_run_state(w, r);
  const render::CameraRef ref{kind, 0};
  const render::Camera cam = render::make_camera(w, s, ref, 640.0 / 480.0);
  for (auto _ : state) {
    r.render(s, cam, 640, 480);
    benchmark::DoNotOptimize(r.color_data()[0]);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(r.gl_renderer_name());
}

void BM_RenderOverview640x480(benchmark::State& state) {
  run(state, render::CameraRef::Kind::Overview);
}
void BM_RenderTop640x480(benchmark::State& state) {
  run(state, render::CameraRef::Kind::Top);
}
void BM_RenderFollow640x480(benchmark::State& state) {
  run(state, render::CameraRef::Kind::Follow);
}

void BM_RenderAndDepth640x480(benchmark::State& state) {
  const WorldSpec& w = world();
  render::Renderer r(w);
  const SimState s = mid_run_state(w, r);
  const render::Camera cam = render::follow_camera(w, s, 0, 640.0 / 480.0);
  render::DepthImage depth;
  for (auto _ : state) {
    r.render(s, cam, 640, 480);
    r.read_depth(depth);
    benchmark::DoNotOptimize(depth.z_m[0]);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PngWrite640x480(benchmark::State& state) {
  const WorldSpec& w = world();
  render::Renderer r(w);
  const SimState s = mid_run_state(w, r);
  r.render(s, render::overview_camera(w, 640.0 / 480.0), 640, 480);
  char path[] = "/tmp/cmasim_render_bench_XXXXXX.png";
  const int fd = mkstemps(path, 4);
  if (fd >= 0) close(fd);
  for (auto _ : state) render::write_png(path, 640, 480, r.color_data(), 1);
  std::remove(path);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_RenderOverview640x480)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderTop640x480)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderFollow640x480)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderAndDepth640x480)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PngWrite640x480)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
