// The 3D closed loop on the shipped world: perceived obstacles reach the planner through the
// engine's ObstacleSource, the run is deterministic, and sensing allocates nothing per tick.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "allocation_hook.hpp"
#include "cmasim/engine/simulation.hpp"
#include "cmasim/perception/perception_system.hpp"
#include "cmasim/recording/run.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace cmasim::perception {
namespace {

std::unique_ptr<const WorldSpec> load(double duration) {
  Diagnostics diag;
  LoadOptions o;
  o.duration = duration;
  auto w = load_world_file(std::string(CMASIM_SOURCE_DIR) + "/worlds/perceived_room.yaml", o, diag);
  EXPECT_TRUE(w);
  return w;
}

// A sensor that sees no obstacle has no detection rate (NaN, null in summary.json), not 1:
// the summary once said 1 for a sensor whose look_at had overflowed to NaN.
TEST(PerceptionStats, NothingInViewIsNoRate) {
  Diagnostics diag;
  const auto w = load_world_text(R"(
duration: 0.2
arena: {size: [4, 4, 3]}
obstacles:
  - {shape: sphere, radius: 0.2, position: [3.5, 3.5, 0.5]}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [1, 2, 1]}
sensors: [{name: s, position: [0.5, 0.5, 2.9], look_at: [0.2, 0.2, 0], rate: 30}]
)",
                                 "<nothing-in-view>", ".", {}, diag);
  ASSERT_TRUE(w);
  PerceptionSystem p(*w, {});
  Simulation sim(*w);
  sim.set_obstacle_source(&p);
  while (sim.step() == StepStatus::Running) {
  }
  const PerceptionStats s = p.stats();
  EXPECT_GT(s.frames, 0);
  EXPECT_EQ(s.in_view, 0);
  EXPECT_TRUE(std::isnan(s.detection_rate()));
  EXPECT_TRUE(std::isnan(s.p95_error_m));
}

TEST(PerceivedRoom, PlansOnWhatTheCeilingSensorsSee) {
  const auto w = load(3.0);
  ASSERT_TRUE(w);
  ASSERT_EQ(w->sensors.size(), 2u);
  ASSERT_EQ(w->communities[0].obstacle_input.kind, ObstacleInputKind::Perceived);
  PerceptionSystem p(*w, {});
  Simulation sim(*w);
  sim.set_obstacle_source(&p);
  std::size_t seen = 0;
  while (sim.step() == StepStatus::Running) seen = std::max(seen, p.obstacles(0).size());
  const PerceptionStats s = p.stats();
  EXPECT_EQ(s.frames, 2 * 90);  // 30 Hz: frames 0..89 of each sensor (t < 3 s)
  EXPECT_GE(seen, 3u);          // the pillars (4) reach the planner as tracks
  EXPECT_LE(seen, 8u);
  EXPECT_GE(s.detection_rate(), 0.95);
  EXPECT_EQ(s.false_blobs, 0);
  EXPECT_LE(s.p95_error_m, 0.05);  // measured 38 mm: off-axis caps and cut-off blobs
  for (const planner::ObstacleState& o : p.obstacles(0)) {
    EXPECT_EQ(o.shape, planner::ObstacleShape::Cylinder);
    // A column up to the blob's back-projected height: the median depth of a ball's cap in the
    // slice lies below its top (1.2 m), measured 1.14 m.
    EXPECT_NEAR(2 * o.half_extents_O.z(), 1.15, 0.06);
  }
}

TEST(PerceivedRoom, SameSeedSameTrajectory) {
  const auto w = load(1.0);
  ASSERT_TRUE(w);
  std::string hash[2];
  for (std::string& h : hash) {
    PerceptionSystem p(*w, {});
    RunOptions ro;
    ro.hash_without_files = true;
    ro.obstacle_source = &p;
    ro.observers.push_back(&p);
    h = run_world(*w, ro).trajectory_sha256;
  }
  EXPECT_FALSE(hash[0].empty());
  EXPECT_EQ(hash[0], hash[1]);
}

TEST(PerceivedRoom, RunWorldRefusesPerceivedPlannersWithoutPerception) {
  const auto w = load(0.1);
  ASSERT_TRUE(w);
  EXPECT_THROW(run_world(*w, RunOptions{}), std::invalid_argument);
}

std::atomic<long> g_allocations{0};
void count(std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}

TEST(PerceivedRoom, SensingAllocatesNothingAfterTheFirstFrames) {
  const auto w = load(2.0);
  ASSERT_TRUE(w);
  PerceptionSystem p(*w, {});
  Simulation sim(*w);
  sim.set_obstacle_source(&p);
  for (int i = 0; i < 40; ++i) sim.step();  // two frames of each sensor: buffers sized
  test::set_allocation_hook(count);
  for (int i = 0; i < 200; ++i) sim.step();
  test::set_allocation_hook(nullptr);
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace cmasim::perception
