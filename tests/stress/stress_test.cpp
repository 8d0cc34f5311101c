// The stress generator and the invariant checker: generated worlds are valid and cover the
// ranges; every check passes on worlds with closed-form behaviour and fires when tightened.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "cmasim/spec/world_loader.hpp"
#include "cmasim/stress/trial.hpp"
#include "cmasim/stress/trial_generator.hpp"

namespace cmasim::stress {
namespace {

std::unique_ptr<const WorldSpec> load(const std::string& yaml) {
  Diagnostics diag;
  auto spec = load_world_text(yaml, "test.yaml", default_world_base_dir(), {}, diag);
  for (const Diagnostic& d : diag.all()) ADD_FAILURE() << format_diagnostic(d);
  return spec;
}

int count(const TrialResult& r, Invariant kind) {
  return static_cast<int>(r.violations[static_cast<int>(kind)]);
}

TEST(StressGenerator, TrialsDependOnSeedAndIndexOnly) {
  EXPECT_EQ(generate_trial(1, 5).yaml, generate_trial(1, 5).yaml);
  EXPECT_NE(generate_trial(1, 5).yaml, generate_trial(1, 6).yaml);
  EXPECT_NE(generate_trial(1, 5).yaml, generate_trial(2, 5).yaml);
  EXPECT_NE(trial_seed(1, 5), trial_seed(1, 6));
  EXPECT_LT(trial_seed(1, 5), 1ull << 53);  // exact in JSON readers that use doubles
}

// 80 trials load without errors and together reach every shape, planner, gravity setting and
// the far ends of the count and speed ranges.
TEST(StressGenerator, TrialsLoadAndCoverTheRanges) {
  std::set<ShapeKind> shapes;
  std::set<planner::PlannerType> planners;
  int max_obstacles = 0, max_drones = 0, gases = 0, with_gravity = 0, static_bodies = 0;
  double max_speed = 0.0, min_radius = 1e9;
  for (int i = 0; i < 80; ++i) {
    const TrialWorld t = generate_trial(1, i);
    auto spec = load(t.yaml);
    ASSERT_TRUE(spec) << t.yaml;
    EXPECT_EQ(spec->seed, t.seed);
    max_obstacles = std::max(max_obstacles, static_cast<int>(spec->obstacles.size()));
    max_drones = std::max(max_drones, static_cast<int>(spec->drones.size()));
    gases += spec->drones.empty() ? 1 : 0;
    for (const ObstacleSpec& o : spec->obstacles) {
      shapes.insert(o.shape);
      with_gravity += o.gravity ? 1 : 0;
      static_bodies += o.mass == 0.0 ? 1 : 0;
      max_speed = std::max(max_speed, o.v_WO_W.norm());
      if (o.shape == ShapeKind::Sphere) min_radius = std::min(min_radius, o.radius);
    }
    for (const CommunitySpec& c : spec->communities) planners.insert(c.planner.type);
  }
  EXPECT_EQ(shapes.size(), 4u);
  EXPECT_EQ(planners.size(), planner::planner_type_names().size());
  EXPECT_LE(max_obstacles, 1000);
  EXPECT_GT(max_obstacles, 300);
  EXPECT_LE(max_drones, 100);
  EXPECT_GT(max_drones, 30);
  EXPECT_GT(gases, 10);
  EXPECT_GT(with_gravity, 0);
  EXPECT_GT(static_bodies, 0);
  EXPECT_GT(max_speed, 10.0);
  EXPECT_LE(max_speed, 30.0);
  EXPECT_LT(min_radius, 0.1);
}

constexpr const char* kGas = R"(
duration: 3
seed: 4
arena: {size: [5, 5, 5]}
obstacles:
  - {random: {count: 40, shape: sphere, radius: [0.1, 0.3], speed: [0.5, 3.0], mass: [0.2, 5]}}
)";

// A zero-g sphere gas passes every check, with energy to 1e-3 and momentum (wall impulses
// accounted for) to rounding.
TEST(InvariantChecker, ElasticGasPasses) {
  auto spec = load(kGas);
  ASSERT_TRUE(spec);
  const TrialResult r = run_trial(*spec, 0, {}, /*rerun=*/true);
  EXPECT_TRUE(r.passed()) << (r.first_violations.empty() ? "" : r.first_violations[0].message);
  EXPECT_TRUE(r.conservative);
  EXPECT_LT(r.margins.max_energy_drift, 1e-3);
  EXPECT_LT(r.margins.max_momentum_residual, 1e-12);
  EXPECT_GT(r.contacts[4], 0);  // the walls were hit, so the impulse accounting mattered
  EXPECT_TRUE(r.rerun);
  EXPECT_EQ(r.obstacles_sha256.size(), 64u);
}

// Tightened to zero, the overlap and energy checks fire on the same gas: they are live.
TEST(InvariantChecker, TightenedLimitsFire) {
  auto spec = load(kGas);
  ASSERT_TRUE(spec);
  InvariantLimits tight;
  tight.min_depth = 0.0;
  tight.depth_fraction = 0.0;
  tight.max_overlap_time = 0.0;
  tight.energy_tolerance = 0.0;
  const TrialResult r = run_trial(*spec, 0, tight, false);
  EXPECT_FALSE(r.passed());
  EXPECT_GT(count(r, Invariant::Interpenetration), 0);
  EXPECT_GT(count(r, Invariant::Energy), 0);
  EXPECT_EQ(count(r, Invariant::Momentum), 0);
  ASSERT_FALSE(r.first_violations.empty());
  EXPECT_NE(r.first_violations[0].message.find("test.yaml:"), std::string::npos)
      << r.first_violations[0].message;
}

// Drones flying through moving obstacles: setpoints within vmax, rotors within limits.
TEST(InvariantChecker, DroneWorldPasses) {
  auto spec = load(R"(
duration: 4
arena: {size: [10, 8, 6]}
obstacles:
  - {random: {count: 10, shape: sphere, radius: [0.2, 0.4], speed: [0.5, 1.5]}}
communities:
  - {name: a, model: crazyflie2, count: 4, start: [1, 1, 2], spacing: 0.5, goal: [8, 6, 3]}
  - {name: b, model: quad1kg, count: 2, start: [8, 1, 3], spacing: 1.0, goal: [1, 6, 3],
     planner: {type: straight, vmax: 2}}
planner: {type: cma, vmax: 1.5}
)");
  ASSERT_TRUE(spec);
  const TrialResult r = run_trial(*spec, 0, {}, false);
  EXPECT_TRUE(r.passed()) << (r.first_violations.empty() ? "" : r.first_violations[0].message);
  EXPECT_FALSE(r.conservative);
  EXPECT_GT(r.margins.max_setpoint_ratio, 0.5);
  EXPECT_LE(r.margins.max_setpoint_ratio, 1.0 + 1e-9);
}

// The issue's adversarial world: 50 spheres of 5 cm at 30 m/s in a 2 m box for 60 s. Every
// sphere stays inside (no centre outside a wall for longer than an overlap may last), nothing
// diverges, and the gas keeps its energy: measured 2e-13 (substeps and pairwise impacts; Bullet
// alone lost 97 %), asserted to 1e-9.
TEST(InvariantChecker, AdversarialBoxKeepsEverySphereInside) {
  Diagnostics diag;
  auto spec = load_world_file(
      std::string(CMASIM_SOURCE_DIR) + "/worlds/stress/adversarial_box.yaml", {}, diag);
  ASSERT_TRUE(spec);
  ASSERT_EQ(spec->duration, 60.0);
  const TrialResult r = run_trial(*spec, 0, {}, false);
  EXPECT_EQ(r.outcome, "completed");
  EXPECT_EQ(count(r, Invariant::OutsideArena), 0);
  EXPECT_EQ(count(r, Invariant::NonFinite), 0);
  EXPECT_EQ(count(r, Invariant::Momentum), 0);
  EXPECT_EQ(count(r, Invariant::Energy), 0);
  EXPECT_LT(r.margins.max_energy_drift, 1e-9);
  EXPECT_EQ(r.margins.max_outside, 0.0);
  EXPECT_GT(r.contacts[4], 1000);  // it really is a wall-bashing world
}

TEST(TrialJson, RoundTrips) {
  auto spec = load(kGas);
  ASSERT_TRUE(spec);
  const TrialResult r = run_trial(*spec, 3, {}, false);
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(to_json(trial_from_json(j)), j);
}

}  // namespace
}  // namespace cmasim::stress
