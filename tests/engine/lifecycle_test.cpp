// The Simulation owns its observers' whole lifecycle (on_start, on_step, on_finish once, with
// its real state), and what it computes beyond the tick is asked for explicitly.
#include <gtest/gtest.h>

#include <stdexcept>

#include "cmasim/engine/simulation.hpp"
#include "cmasim/recording/run.hpp"
#include "test_worlds.hpp"

namespace cmasim {
namespace {

const char* kWorld = R"(
duration: 0.5
arena: {size: [6, 6, 4]}
obstacles:
  - {shape: sphere, radius: 0.2, position: [5.5, 3, 2], velocity: [4, 0, 0]}
communities:
  - {name: a, model: crazyflie2, count: 2, start: [1, 1, 1], spacing: 0.5, goal: [4, 4, 2]}
planner: {type: straight, rate: 48, vmax: 1.0}
)";

// Records the order of the calls it gets.
struct Lifecycle : SimObserver {
  int starts = 0, steps = 0, finishes = 0;
  bool start_before_steps = true, finish_after_steps = true;
  bool complete = true;
  double t_at_finish = -1.0;
  std::int64_t tick_at_finish = -1;
  void on_start(const WorldSpec&, const SimState& s) override {
    ++starts;
    start_before_steps = start_before_steps && steps == 0 && s.tick == 0;
  }
  void on_step(const WorldSpec&, const SimState&) override {
    ++steps;
    start_before_steps = start_before_steps && starts == 1;
    finish_after_steps = finish_after_steps && finishes == 0;
  }
  void on_finish(const WorldSpec&, const SimState& s, bool c) override {
    ++finishes;
    complete = c;
    t_at_finish = s.t;
    tick_at_finish = s.tick;
  }
};

TEST(Lifecycle, StartOnceStepEveryTickFinishOnceWithTheRealState) {
  auto spec = test::load_test_world(kWorld);
  ASSERT_TRUE(spec);
  Simulation sim(*spec);
  Lifecycle obs;
  sim.add_observer(&obs);
  EXPECT_EQ(obs.starts, 0);  // nothing before the first tick
  for (int k = 0; k < 30; ++k) ASSERT_NE(sim.step(), StepStatus::Diverged);
  sim.finish(true);
  sim.finish(false);  // a second call does nothing
  EXPECT_EQ(obs.starts, 1);
  EXPECT_EQ(obs.steps, 30);
  EXPECT_EQ(obs.finishes, 1);
  EXPECT_TRUE(obs.start_before_steps);
  EXPECT_TRUE(obs.finish_after_steps);
  EXPECT_TRUE(obs.complete);
  EXPECT_EQ(obs.tick_at_finish, 30);
  EXPECT_EQ(obs.t_at_finish, sim.state().t);
}

TEST(Lifecycle, FinishBeforeAnyStepStillStartsFirst) {
  auto spec = test::load_test_world(kWorld);
  ASSERT_TRUE(spec);
  Simulation sim(*spec);
  Lifecycle obs;
  sim.add_observer(&obs);
  sim.finish(false);
  EXPECT_EQ(obs.starts, 1);
  EXPECT_EQ(obs.steps, 0);
  EXPECT_EQ(obs.finishes, 1);
  EXPECT_FALSE(obs.complete);
  EXPECT_EQ(obs.tick_at_finish, 0);
}

// An observer that fails (a full disk, a dead ffmpeg) at its tenth step.
struct Failing : SimObserver {
  int steps = 0;
  void on_step(const WorldSpec&, const SimState&) override {
    if (++steps == 10) throw std::runtime_error("recorder failed");
  }
};

TEST(Lifecycle, RunWorldFinishesEveryObserverWhenOneThrows) {
  auto spec = test::load_test_world(kWorld);
  ASSERT_TRUE(spec);
  Lifecycle obs;
  Failing failing;
  RunOptions options;
  options.observers = {&obs, &failing};
  EXPECT_THROW(run_world(*spec, options), std::runtime_error);
  EXPECT_EQ(obs.starts, 1);
  EXPECT_EQ(obs.finishes, 1);
  EXPECT_FALSE(obs.complete);
  EXPECT_EQ(obs.tick_at_finish, 10);  // its real state, not an empty one
}

TEST(SimulationOptions, ImpulseTrackingIsAnExplicitOption) {
  auto spec = test::load_test_world(kWorld);
  ASSERT_TRUE(spec);
  {
    Simulation sim(*spec);
    EXPECT_THROW((void)sim.static_impulse_on_obstacles(), std::logic_error);
  }
  // The 4 m/s sphere 0.3 m from the +x wall hits it within the run: the wall's impulse on it is
  // about -2 m v along x (restitution 1), and nothing else touches it.
  SimulationOptions options;
  options.track_static_impulse = true;
  Simulation sim(*spec, options);
  EXPECT_EQ(sim.static_impulse_on_obstacles(), Vec3::Zero());
  Vec3 total = Vec3::Zero();
  for (int k = 0; k < 60; ++k) {
    ASSERT_NE(sim.step(), StepStatus::Diverged);
    total += sim.static_impulse_on_obstacles();
  }
  const double m = spec->obstacles[0].mass;
  EXPECT_NEAR(total.x(), -2.0 * m * 4.0, 1e-6 * m * 4.0);
  EXPECT_NEAR(total.y(), 0.0, 1e-9);
  EXPECT_NEAR(sim.state().obstacles[0].v_WO_W.x(), -4.0, 1e-6);
}

}  // namespace
}  // namespace cmasim
