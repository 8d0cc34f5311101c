// `random:` obstacle blocks: deterministic per seed, different across seeds, never
// overlapping each other, the fixed obstacles, the drones' starts or the walls.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>

#include "allocation_hook.hpp"
#include "loader/community_reader.hpp"
#include "loader/random_placement.hpp"
#include "test_util.hpp"

// Largest single allocation made while `g_track` is set: refusing a huge count must not try
// to allocate for it first.
namespace {
std::atomic<bool> g_track{false};
std::atomic<std::size_t> g_largest{0};
const bool g_hooked = (cmasim::test::set_allocation_hook([](std::size_t n) {
                         if (!g_track.load(std::memory_order_relaxed)) return;
                         std::size_t prev = g_largest.load(std::memory_order_relaxed);
                         while (n > prev && !g_largest.compare_exchange_weak(prev, n)) {
                         }
                       }),
                       true);
}  // namespace

namespace cmasim {
namespace {

const char* kWorld = R"(
duration: 10
arena: {size: [12, 10, 6]}
obstacles:
  - {shape: box, size: [2, 2, 2], position: [6, 5, 3], mass: 0}
  - {random: {count: 60, shape: sphere, radius: [0.2, 0.5], speed: [0.5, 2.0]}}
  - {random: {count: 20, shape: cylinder, radius: [0.1, 0.3], height: [0.5, 1.0], mass: [1, 2]}}
  - {random: {count: 20, shape: box, size: [0.3, 0.6]}}
communities:
  - {name: a, model: crazyflie2, count: 9, start: [1, 1, 1], spacing: 0.5, goal: [10, 8, 4]}
)";

std::unique_ptr<const WorldSpec> load(std::uint64_t seed, const std::string& yaml = kWorld) {
  Diagnostics diag;
  LoadOptions opt;
  opt.seed = seed;
  auto w = test::load_text(yaml, diag, opt);
  EXPECT_NE(w, nullptr) << test::dump(diag);
  return w;
}

TEST(RandomPlacement, SameSeedSameWorldBitForBit) {
  const auto a = load(7), b = load(7);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->obstacles.size(), 101u);
  ASSERT_EQ(a->obstacles.size(), b->obstacles.size());
  for (std::size_t i = 0; i < a->obstacles.size(); ++i) {
    const ObstacleSpec &x = a->obstacles[i], &y = b->obstacles[i];
    EXPECT_EQ(x.p_WO, y.p_WO) << i;  // exact, not approximate
    EXPECT_EQ(x.v_WO_W, y.v_WO_W) << i;
    EXPECT_EQ(x.radius, y.radius) << i;
    EXPECT_EQ(x.size, y.size) << i;
    EXPECT_EQ(x.height, y.height) << i;
    EXPECT_EQ(x.mass, y.mass) << i;
  }
}

TEST(RandomPlacement, DifferentSeedsDifferentWorlds) {
  const auto a = load(7), b = load(8);
  ASSERT_TRUE(a && b);
  int moved = 0;
  for (std::size_t i = 1; i < a->obstacles.size(); ++i)
    moved += (a->obstacles[i].p_WO - b->obstacles[i].p_WO).norm() > 1e-6;
  EXPECT_EQ(moved, 100);  // every random obstacle; the fixed box stays
  EXPECT_EQ(a->obstacles[0].p_WO, b->obstacles[0].p_WO);
}

TEST(RandomPlacement, NoOverlapsWithAnythingForManySeeds) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto w = load(seed);
    ASSERT_TRUE(w);
    const auto& obs = w->obstacles;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const ObstacleSpec& o = obs[i];
      if (!o.from_random) continue;
      const Vec3 h = o.geometry.half_extents_O;
      // Inside the walls with its whole shape (axis-aligned: random obstacles are not rotated).
      EXPECT_TRUE((o.p_WO - h).minCoeff() >= 0.0) << seed << " " << i;
      EXPECT_TRUE(((o.p_WO + h).array() <= w->arena.size.array()).all()) << seed << " " << i;
      for (std::size_t j = 0; j < obs.size(); ++j) {
        if (j == i) continue;
        const double gap = (o.p_WO - obs[j].p_WO).norm() - o.geometry.bounding_radius -
                           obs[j].geometry.bounding_radius;
        EXPECT_GE(gap, 0.0) << "seed " << seed << ": obstacles " << i << " and " << j;
      }
      for (const DroneSpec& d : w->drones) {
        const double r = w->models[d.model].bounding_radius();
        EXPECT_GE((o.p_WO - d.start_W).norm() - o.geometry.bounding_radius - r, 0.25 - 1e-12)
            << "seed " << seed << ": obstacle " << i << " too close to a drone start";
      }
    }
  }
}

TEST(RandomPlacement, DrawsFollowTheBlock) {
  const auto w = load(3);
  ASSERT_TRUE(w);
  int spheres = 0, cylinders = 0, boxes = 0;
  for (const ObstacleSpec& o : w->obstacles) {
    if (!o.from_random) continue;
    EXPECT_EQ(o.loc.file, "inline.yaml");
    if (o.shape == ShapeKind::Sphere) {
      ++spheres;
      EXPECT_EQ(o.loc.line, 6);
      EXPECT_GE(o.radius, 0.2);
      EXPECT_LE(o.radius, 0.5);
      EXPECT_GE(o.v_WO_W.norm(), 0.5 - 1e-12);
      EXPECT_LE(o.v_WO_W.norm(), 2.0 + 1e-12);
      EXPECT_DOUBLE_EQ(o.mass, 1.0);
    } else if (o.shape == ShapeKind::Cylinder) {
      ++cylinders;
      EXPECT_GE(o.height, 0.5);
      EXPECT_LE(o.height, 1.0);
      EXPECT_GE(o.mass, 1.0);
      EXPECT_LE(o.mass, 2.0);
      EXPECT_EQ(o.v_WO_W, Vec3::Zero());  // speed defaults to 0
    } else if (o.shape == ShapeKind::Box) {
      ++boxes;
      EXPECT_GE(o.size.minCoeff(), 0.3);
      EXPECT_LE(o.size.maxCoeff(), 0.6);
      EXPECT_DOUBLE_EQ(o.radius, ObstacleSpec{}.radius);  // unused dimensions keep defaults
    }
    EXPECT_FALSE(o.gravity);
  }
  EXPECT_EQ(spheres, 60);
  EXPECT_EQ(cylinders, 20);
  EXPECT_EQ(boxes, 20);
}

TEST(RandomPlacement, DirectionsAreSpread) {
  // 60 spheres of random direction: the mean unit velocity of a uniform distribution is 0,
  // with a standard deviation of 1/sqrt(3*60) = 0.075 per axis; 0.3 is 4 sigma.
  const auto w = load(11);
  ASSERT_TRUE(w);
  Vec3 mean = Vec3::Zero();
  for (const ObstacleSpec& o : w->obstacles)
    if (o.shape == ShapeKind::Sphere) mean += o.v_WO_W.normalized() / 60.0;
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.3) << mean.transpose();
}

TEST(RandomPlacement, EarlierBlocksDoNotDependOnLaterOnes) {
  const std::string one =
      "duration: 1\narena: {size: [10, 10, 10]}\nobstacles:\n"
      "  - {random: {count: 10, radius: 0.3}}\n";
  const auto a = load(5, one);
  const auto b = load(5, one + "  - {random: {count: 10, radius: 0.4}}\n");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(b->obstacles.size(), 20u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a->obstacles[i].p_WO, b->obstacles[i].p_WO) << i;
}

TEST(RandomPlacement, SeedOffsetAndRegion) {
  const std::string base = "duration: 1\narena: {size: [10, 10, 10]}\nobstacles:\n";
  const auto a = load(5, base + "  - {random: {count: 5, radius: 0.3}}\n");
  const auto b = load(5, base + "  - {random: {count: 5, radius: 0.3, seed: 1}}\n");
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->obstacles[0].p_WO, b->obstacles[0].p_WO);
  const auto c =
      load(5, base + "  - {random: {count: 30, radius: 0.2, region: [[2, 3, 4], [5, 6, 7]]}}\n");
  ASSERT_TRUE(c);
  for (const ObstacleSpec& o : c->obstacles) {
    EXPECT_TRUE(((o.p_WO.array() - 0.2) >= Vec3(2, 3, 4).array()).all()) << o.p_WO.transpose();
    EXPECT_TRUE(((o.p_WO.array() + 0.2) <= Vec3(5, 6, 7).array()).all()) << o.p_WO.transpose();
  }
}

TEST(RandomPlacement, UnplaceableBlockIsAnErrorAtTheBlock) {
  Diagnostics diag;
  const auto w = test::load_text(
      "duration: 1\narena: {size: [4, 4, 4]}\nobstacles:\n"
      "  - {random: {count: 60, radius: 0.5}}\n",
      diag);
  EXPECT_EQ(w, nullptr);
  EXPECT_TRUE(test::has_error(diag, 4, 14, "cannot place obstacle")) << test::dump(diag);
}

// Fast obstacles of every shape around drones near a wall and in the middle of the arena.
const char* kCourseWorld = R"(
duration: 10
arena: {size: [10, 8, 5]}
obstacles:
  - {random: {count: 60, shape: sphere, radius: [0.2, 0.5], speed: [1.5, 3.0]}}
  - {random: {count: 15, shape: box, size: [0.3, 0.8], speed: [1.0, 2.0]}}
  - {random: {count: 15, shape: cylinder, radius: [0.1, 0.3], height: [0.4, 1.2], speed: [1, 2]}}
communities:
  - {name: a, model: crazyflie2, count: 4, start: [0.5, 0.5, 0.5], spacing: 0.4, goal: [9, 7, 4]}
  - {name: b, model: quad1kg, count: 2, start: [5, 4, 2.5], spacing: 1.0, goal: [1, 7, 4]}
)";

// The centre of an axis-aligned obstacle at time t, flying at v from p0 and reflected by the
// walls: on each axis its straight path folded into [h, size - h] (closed form, unlike the
// loader's bounce by bounce).
Vec3 folded_centre(const ObstacleSpec& o, const Vec3& arena, double t) {
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    const double lo = o.geometry.half_extents_O[k], len = arena[k] - 2.0 * lo;
    if (len <= 0.0) {
      p[k] = lo;
      continue;
    }
    double m = std::fmod(o.p_WO[k] + o.v_WO_W[k] * t - lo, 2.0 * len);
    if (m < 0.0) m += 2.0 * len;
    p[k] = lo + (m <= len ? m : 2.0 * len - m);
  }
  return p;
}

// Issue 24: no random obstacle can reach a drone's start within 2 s at its drawn velocity,
// bounces off the walls included. Sampled every 0.5 ms; the old placement (clearance at t = 0
// only) fails this on every seed.
TEST(RandomPlacement, NoCourseToADroneStartForManySeeds) {
  constexpr int kSamples = 4000;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto w = load(seed, kCourseWorld);
    ASSERT_TRUE(w);
    ASSERT_EQ(w->obstacles.size(), 90u);
    for (std::size_t i = 0; i < w->obstacles.size(); ++i) {
      const ObstacleSpec& o = w->obstacles[i];
      // Between two samples the centre moves |v| dt; the path can come that much closer.
      const double slack = o.v_WO_W.norm() * loader::kStartGraceTime / kSamples;
      for (const DroneSpec& d : w->drones) {
        const double reach = o.geometry.bounding_radius + w->models[d.model].bounding_radius() +
                             loader::kSpawnClearance;
        double closest = 1e300;
        for (int s = 0; s <= kSamples; ++s) {
          const double t = loader::kStartGraceTime * s / kSamples;
          closest = std::min(closest, (folded_centre(o, w->arena.size, t) - d.start_W).norm());
        }
        EXPECT_GE(closest, reach - slack)
            << "seed " << seed << ": obstacle " << i << " at " << o.p_WO.transpose() << " moving "
            << o.v_WO_W.transpose() << " reaches the start " << d.start_W.transpose();
      }
    }
  }
}

// The course is followed through its bounces: a sphere heading for the wall beside a drone
// comes back at it (its straight path misses the start by 1.06 m, the reach is 0.61 m).
TEST(StartGuard, FollowsTheCourseThroughBounces) {
  const auto w =
      load(0,
           "duration: 1\narena: {size: [6, 6, 4]}\ncommunities:\n"
           "  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [5, 5, 3]}\n");
  ASSERT_TRUE(w);
  const loader::StartGuard guard(*w);
  const Vec3 half = Vec3::Constant(0.3);
  const Vec3 v = Vec3(-1.0, -1.0, 0.0).normalized() * 2.0;
  EXPECT_TRUE(guard.on_course(Vec3(0.5, 2.0, 1.0), v, half, 0.3));
  // Too slow to come back within 2 s; at rest; heading away from the wall and the start.
  EXPECT_FALSE(guard.on_course(Vec3(0.5, 2.0, 1.0), v * 0.05, half, 0.3));
  EXPECT_FALSE(guard.on_course(Vec3(0.5, 2.0, 1.0), Vec3::Zero(), half, 0.3));
  EXPECT_FALSE(guard.on_course(Vec3(0.5, 2.0, 1.0), Vec3(0.0, 2.0, 0.0), half, 0.3));
  // Straight at the start from 4 m away: at 2 m/s it comes within reach after 1.7 s; at
  // 1.5 m/s it is still 1 m away after 2 s.
  EXPECT_TRUE(guard.on_course(Vec3(5.0, 1.0, 1.0), Vec3(-2.0, 0.0, 0.0), half, 0.3));
  EXPECT_FALSE(guard.on_course(Vec3(5.0, 1.0, 1.0), Vec3(-1.5, 0.0, 0.0), half, 0.3));
  // A path of more bounces than followed (1000 m/s): bounded by a sphere, and quick.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(guard.on_course(Vec3(4.0, 4.0, 2.0), Vec3(1000.0, 310.0, 70.0), half, 0.3));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
}

// A block that cannot keep off a drone's course: an error at the block, after bounded work.
TEST(RandomPlacement, ImpossibleCourseIsAnErrorAtTheBlock) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    Diagnostics diag;
    LoadOptions opt;
    opt.seed = seed;
    const auto t0 = std::chrono::steady_clock::now();
    const auto w = test::load_text(
        "duration: 1\narena: {size: [1.6, 1.6, 1.6]}\nobstacles:\n"
        "  - {random: {count: 3, radius: 0.1, speed: [50, 50]}}\ncommunities:\n"
        "  - {name: a, model: crazyflie2, count: 1, start: [0.8, 0.8, 0.8], goal: [0.8, 0.8, "
        "1.2]}\n",
        diag, opt);
    EXPECT_EQ(w, nullptr);
    EXPECT_TRUE(test::has_error(diag, 4, 14, "on a course that reaches a drone's start within 2 s"))
        << test::dump(diag);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  }
}

TEST(HugeCounts, RefusedWithoutAllocating) {
  const char* worlds[] = {
      "duration: 1\narena: {size: [4, 4, 4]}\nobstacles: [{random: {count: 1e9, radius: 0.1}}]\n",
      "duration: 1\narena: {size: [4, 4, 4]}\nobstacles: [{random: {count: 4294967297, radius: "
      "0.1}}]\n",
      "duration: 1\narena: {size: [4, 4, 4]}\ncommunities: [{name: a, model: crazyflie2, "
      "count: 1e9, start: [1, 1, 1], goal: [2, 2, 2]}]\n",
      "duration: 1\narena: {size: [4, 4, 4]}\ncommunities: [{name: a, model: crazyflie2, "
      "count: 99999999999999999999, start: [1, 1, 1], goal: [2, 2, 2]}]\n",
  };
  for (const char* yaml : worlds) {
    Diagnostics diag;
    g_largest = 0;
    g_track = true;
    const auto w = test::load_text(yaml, diag);
    g_track = false;
    EXPECT_EQ(w, nullptr) << yaml;
    EXPECT_TRUE(diag.has_errors());
    // Nothing near count * sizeof(element) (>= 40 GB): the largest block is assimp's 16 MiB read
    // buffer for the Crazyflie's render mesh.
    EXPECT_LE(g_largest.load(), std::size_t{16} << 20) << yaml;
  }
}

TEST(HugeCounts, TotalDronesAreBoundedAcrossCommunities) {
  std::string yaml = "duration: 1\narena: {size: [100000, 100000, 10]}\ncommunities:\n";
  for (int i = 0; i < 3; ++i)
    yaml += "  - {name: c" + std::to_string(i) + ", model: crazyflie2, count: 50000, start: [1, " +
            std::to_string(1 + 10000 * i) + ", 1], goal: [2, 2, 2], formation: none}\n";
  Diagnostics diag;
  const auto w = test::load_text(yaml, diag);
  EXPECT_EQ(w, nullptr);
  EXPECT_TRUE(test::has_error(diag, 6, 42, "too many drones")) << test::dump(diag);
}

}  // namespace
}  // namespace cmasim
