// The tick allocates nothing with a depth sensor either, as engine_alloc_tests' TickLoop checks
// without one: a recorded run (trajectory files and perception.csv) of a world with a ceiling
// sensor and a community planning on what it perceives, counted from the first tick.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>

#include "allocation_hook.hpp"
#include "cmasim/perception/perception_system.hpp"
#include "cmasim/recording/run.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace cmasim::perception {
namespace {

std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};

struct CountWindow : SimObserver {
  double to_s = 0.0;
  void on_start(const WorldSpec&, const SimState&) override { g_counting.store(true); }
  void on_step(const WorldSpec&, const SimState& s) override { g_counting.store(s.t < to_s); }
};

TEST(TickLoopWithSensor, CounterSeesAnAllocation) {
  test::set_allocation_hook([](std::size_t) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  });
  g_allocations = 0;
  g_counting = true;
  auto* p = new std::vector<int>(8);
  g_counting = false;
  delete p;
  test::set_allocation_hook(nullptr);
  EXPECT_GE(g_allocations.load(), 2);
}

TEST(TickLoopWithSensor, AllocatesNothingFromTheFirstTick) {
  Diagnostics diag;
  const auto spec = load_world_text(R"(
duration: 1.5
seed: 5
physics: {rate: 240}
arena: {size: [4, 3, 3]}
sensors:
  - {name: ceiling, position: [2, 1.5, 2.9], look_at: [2, 1.5, 0], rate: 30, noise: realistic,
     shadows: true, obstacle_slice: [1.6, 2.6]}
obstacles:
  - {shape: sphere, radius: 0.2, position: [2.2, 1.4, 1.0], velocity: [0.3, 0.2, 0]}
  - {shape: box, size: [0.3, 0.3, 0.3], position: [1.2, 1.8, 0.9], velocity: [0, -0.2, 0]}
communities:
  - {name: seen, model: crazyflie2, count: 2, start: [0.6, 1.2, 0.6], goal: [3.4, 1.8, 0.6],
     planner: {type: cma, obstacles: perceived, sensor: ceiling}}
  - {name: truth, model: crazyflie2, count: 1, start: [0.6, 2.4, 0.6], goal: [3.4, 0.6, 0.6],
     planner: {type: cma}}
record: {rate: 60}
)",
                                    "alloc.yaml", ".", LoadOptions{}, diag);
  ASSERT_TRUE(spec) << (diag.all().empty() ? "" : format_diagnostic(diag.all().front()));
  const std::string dir =
      (std::filesystem::path(::testing::TempDir()) / "cmasim_alloc_sensor").string();
  std::filesystem::remove_all(dir);
  PerceptionOptions po;
  po.out = OutputDir::open(dir);
  PerceptionSystem perception(*spec, po);
  CountWindow window;
  window.to_s = 1.2;  // the end writes the summary
  RunOptions options;
  options.out = po.out;
  options.obstacle_source = &perception;
  options.observers = {&perception, &window};
  test::set_allocation_hook([](std::size_t) {
    if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  });
  g_allocations = 0;
  const RunResult r = run_world(*spec, options);
  g_counting = false;
  test::set_allocation_hook(nullptr);
  EXPECT_EQ(r.outcome, RunOutcome::Completed);
  EXPECT_GE(perception.stats().frames, 36);  // 30 Hz over 1.2 s at least: the sensor did work
  EXPECT_GT(perception.stats().matched_blobs, 0);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/perception.csv"));
}

}  // namespace
}  // namespace cmasim::perception
