// Frame to frame: the cached background follows the camera and the static obstacles, casts are
// deterministic, cast() allocates nothing, and misuse is refused.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "allocation_hook.hpp"
#include "caster_checks.hpp"
#include "test_scenes.hpp"

namespace cmasim::perception {
namespace {

std::atomic<long> g_allocations{0};

// Counts the allocations made from its construction to stop() (or its end).
class AllocationCount {
 public:
  AllocationCount() {
    g_allocations = 0;
    cmasim::test::set_allocation_hook(
        [](std::size_t) { g_allocations.fetch_add(1, std::memory_order_relaxed); });
  }
  ~AllocationCount() { stop(); }
  AllocationCount(const AllocationCount&) = delete;
  AllocationCount& operator=(const AllocationCount&) = delete;
  long stop() {
    cmasim::test::set_allocation_hook(nullptr);
    return g_allocations.load();
  }
};

using namespace pinhole;

using render::test::initial_state;

// Every kind of body, moving and static, in view of a camera 2.1 m above the floor.
WorldSpec busy_world() {
  WorldSpec w = render::test::small_world();
  w.arena.size = Vec3(6, 5, 3);
  w.meshes.push_back(test::cube_mesh(0.3));
  for (int i = 0; i < 30; ++i) {
    ObstacleSpec o;
    o.shape = static_cast<ShapeKind>(i % 4);
    o.radius = 0.05 + 0.01 * (i % 5);
    o.size = Vec3(0.1, 0.15, 0.2);
    o.height = 0.3;
    o.mesh = 1;
    o.p_WO = Vec3(2.0 + 0.3 * (i % 6), 1.6 + 0.35 * (i / 6), 0.2 + 0.05 * (i % 3));
    o.q_WO = Quat(Eigen::AngleAxisd(0.3 * i, Vec3(1, 0.5, 0.2).normalized()));
    w.obstacles.push_back(o);
  }
  w.obstacles[5].mass = 0.0;  // static: part of the cached background
  w.obstacles[6].mass = 0.0;
  return w;
}

// The state after t seconds of made-up motion (no engine: only poses matter here).
void move(const WorldSpec& w, SimState& s, double t) {
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    if (w.obstacles[i].mass == 0.0) continue;
    s.obstacles[i].p_WO = w.obstacles[i].p_WO + 0.2 * Vec3(std::sin(t + i), std::cos(2 * t + i), 0);
    s.obstacles[i].q_WO = Quat(Eigen::AngleAxisd(t + 0.1 * i, Vec3(0.3, 1, 0.1).normalized()));
  }
  for (std::size_t i = 0; i < s.drones.size(); ++i) {
    s.drones[i].p_WB = w.drones[i].start_W + Vec3(0.5 * t, 0.1 * i, 0.2);
    s.drones[i].q_WB = Quat(Eigen::AngleAxisd(0.2 * t, Vec3::UnitX()));
  }
}

const Eigen::Isometry3d kDown = test::looking_down(Vec3(2.8, 2.4, 2.1));
const Eigen::Isometry3d kOther = test::looking_at(Vec3(1, 1, 2.5), Vec3(3, 3, 0));

// The busy world, its initial state and a Kinect-sized caster with its output image.
struct Rig {
  const WorldSpec w = busy_world();
  const Intrinsics k = test::kinect_intrinsics();
  SimState s = initial_state(w);
  DepthCaster c{w, k};
  std::vector<float> z = std::vector<float>(c.pixel_count());
  // What a fresh caster makes of the same state and pose.
  std::vector<float> fresh(const Eigen::Isometry3d& T_WC) const {
    return test::cast_once(w, s, T_WC, k);
  }
};

TEST(CasterFrames, CameraPoseChangeRebuildsTheBackground) {
  Rig r;
  r.c.cast(r.s, kDown, r.z);
  r.c.cast(r.s, kOther, r.z);
  EXPECT_EQ(r.z, r.fresh(kOther));
  r.c.cast(r.s, kDown, r.z);
  EXPECT_EQ(r.z, r.fresh(kDown));
}

TEST(CasterFrames, StaticObstacleFollowsItsStatePose) {
  Rig r;
  r.c.cast(r.s, kDown, r.z);
  const std::vector<float> before = r.z;
  r.s.obstacles[5].p_WO += Vec3(0.4, 0.0, 0.3);  // someone moved a static body
  r.c.cast(r.s, kDown, r.z);
  EXPECT_NE(r.z, before);
  EXPECT_EQ(r.z, r.fresh(kDown));
}

TEST(CasterFrames, ACameraThatMovesEveryFrameLeavesTheKeptBackgroundAlone) {
  Rig r;
  r.c.cast(r.s, kDown, r.z);  // kept
  r.s.obstacles[5].p_WO += Vec3(0.3, 0.2, 0.0);
  for (int f = 0; f < 3; ++f) {  // drawn from poses that change every cast, not kept
    Eigen::Isometry3d T = kOther;
    T.translation().x() += 0.01 * f;
    r.c.cast(r.s, T, r.z);
    ASSERT_EQ(r.z, r.fresh(T)) << "cast " << f;
  }
  r.c.cast(r.s, kDown, r.z);  // the kept image is stale: the static body moved since
  EXPECT_EQ(r.z, r.fresh(kDown));
  r.c.cast(r.s, kDown, r.z);  // and now from the image kept by the cast before
  EXPECT_EQ(r.z, r.fresh(kDown));
}

TEST(CasterFrames, SameInputsGiveIdenticalBytes) {
  const WorldSpec w = busy_world();
  const Intrinsics k = test::kinect_intrinsics();
  SimState s = initial_state(w);
  DepthCaster a(w, k), b(w, k);
  std::vector<float> za(a.pixel_count()), zb(b.pixel_count()), first;
  for (int f = 0; f < 5; ++f) {
    move(w, s, 0.1 * f);
    a.cast(s, kDown, za);
    b.cast(s, kDown, zb);
    ASSERT_EQ(0, std::memcmp(za.data(), zb.data(), za.size() * sizeof(float))) << "frame " << f;
    if (f == 0) first = za;
  }
  // And again from a caster that has seen other frames in between.
  move(w, s, 0.0);
  a.cast(s, kDown, za);
  EXPECT_EQ(0, std::memcmp(za.data(), first.data(), za.size() * sizeof(float)));
}

TEST(CasterFrames, CounterSeesAnAllocation) {
  AllocationCount count;
  auto* p = new std::vector<int>(8);
  const long n = count.stop();
  delete p;
  EXPECT_GE(n, 2);  // the vector object and its buffer: the hook is live
}

TEST(CasterFrames, CastAllocatesNothingFromTheFirstFrame) {
  Rig r;
  AllocationCount count;
  for (int f = 0; f < 20; ++f) {
    move(r.w, r.s, 0.05 * f);
    if (f == 10) r.s.obstacles[6].p_WO.x() += 0.1;    // a static body moved: background rebuilt
    r.c.cast(r.s, f % 7 == 3 ? kOther : kDown, r.z);  // and a camera pose change now and then
  }
  EXPECT_EQ(count.stop(), 0);
  int hits = 0;
  for (float v : r.z) hits += v > 0.0f;
  EXPECT_EQ(hits, static_cast<int>(r.z.size()));  // the room is closed: every ray hits something
}

TEST(CasterFrames, MisuseIsRefused) {
  const WorldSpec w = busy_world();
  Intrinsics k = test::kinect_intrinsics();
  DepthCaster c(w, k);
  std::vector<float> small(100);
  EXPECT_THROW(c.cast(initial_state(w), kDown, small), std::invalid_argument);
  Intrinsics bad = k;
  bad.fx = 0.0;
  EXPECT_THROW(DepthCaster(w, bad), std::invalid_argument);
  bad = k;
  bad.width = 0;
  EXPECT_THROW(DepthCaster(w, bad), std::invalid_argument);
  bad = k;
  bad.cy = std::nan("");
  EXPECT_THROW(DepthCaster(w, bad), std::invalid_argument);
  DepthCasterOptions o;
  o.near_m = 0.0;
  EXPECT_THROW(DepthCaster(w, k, o), std::invalid_argument);
}

}  // namespace
}  // namespace cmasim::perception
