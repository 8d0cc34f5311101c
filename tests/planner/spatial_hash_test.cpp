// The spatial hash against brute force, and the shape queries against closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <vector>

#include "cmasim/planner/metrics.hpp"
#include "cmasim/planner/obstacle_geometry.hpp"
#include "cmasim/planner/spatial_hash.hpp"

namespace cmasim::planner {
namespace {

struct Rng {  // splitmix64
  std::uint64_t s;
  double next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

TEST(SpatialHash, BoxQueriesFindExactlyThePointsInRangeOnce) {
  Rng rng{1};
  std::vector<Vec3> p(500);
  for (Vec3& q : p) q = Vec3(rng.next() * 20, rng.next() * 10, rng.next() * 3);
  for (bool planar : {false, true}) {
    SpatialHash h;
    h.build_points(p, 0.7, planar);
    for (int k = 0; k < 50; ++k) {
      const Vec3 q(rng.next() * 22 - 1, rng.next() * 12 - 1, rng.next() * 3);
      const double r = 0.2 + rng.next();
      std::multiset<int> found;
      h.for_each_in_box(q - Vec3::Constant(r), q + Vec3::Constant(r), [&](int i) {
        if (((planar ? Vec3(p[i] - q).head<2>().norm() : (p[i] - q).norm())) <= r) found.insert(i);
      });
      std::multiset<int> want;
      for (int i = 0; i < 500; ++i)
        if ((planar ? Vec3(p[i] - q).head<2>().norm() : (p[i] - q).norm()) <= r) want.insert(i);
      EXPECT_EQ(found, want) << k;
    }
  }
}

TEST(SpatialHash, PointQueriesFindEveryBoxThatContainsThePointOnce) {
  Rng rng{2};
  std::vector<Vec3> lo(200), hi(200);
  for (int i = 0; i < 200; ++i) {
    const Vec3 c(rng.next() * 20, rng.next() * 10, rng.next() * 3);
    const double r = 0.1 + 2.0 * rng.next() * rng.next();
    lo[i] = c - Vec3::Constant(r);
    hi[i] = c + Vec3::Constant(r);
  }
  SpatialHash h;
  h.build_boxes(lo, hi, 1.0, false);
  for (int k = 0; k < 200; ++k) {
    const Vec3 q(rng.next() * 20, rng.next() * 10, rng.next() * 3);
    std::multiset<int> found;
    h.for_each_at(q, [&](int i) {
      if ((q.array() >= lo[i].array()).all() && (q.array() <= hi[i].array()).all()) found.insert(i);
    });
    std::multiset<int> want;
    for (int i = 0; i < 200; ++i)
      if ((q.array() >= lo[i].array()).all() && (q.array() <= hi[i].array()).all()) want.insert(i);
    EXPECT_EQ(found, want);
  }
}

// The ring search finds the exact nearest point, visits each point at most once, and its lower
// bound never exceeds the true distance of a point it has not visited yet. Queries inside and
// outside the points' box (clamped cells), dense and sparse points, 3D and planar grids.
TEST(SpatialHash, RingSearchFindsTheNearestPointAndItsBoundHolds) {
  Rng rng{7};
  for (const int count : {1, 40, 800}) {
    std::vector<Vec3> p(count);
    for (Vec3& q : p) q = Vec3(rng.next() * 20, rng.next() * 10, rng.next() * 3);
    for (bool planar : {false, true}) {
      const auto dist = [&](int i, const Vec3& q) {
        return planar ? Vec3(p[i] - q).head<2>().norm() : (p[i] - q).norm();
      };
      SpatialHash h;
      h.build_points(p, 0.45, planar);
      for (int k = 0; k < 300; ++k) {
        const Vec3 q(rng.next() * 30 - 5, rng.next() * 20 - 5, rng.next() * 9 - 3);
        double best = 1e300;
        std::vector<char> seen(count, 0);
        int bound_checks = 0;
        h.for_each_by_ring(
            q,
            [&](int i) {
              EXPECT_FALSE(seen[i]) << "visited twice";
              seen[i] = 1;
              best = std::min(best, dist(i, q));
            },
            [&](double bound) {
              ++bound_checks;
              for (int i = 0; i < count; ++i) {
                if (!seen[i]) {
                  EXPECT_LE(bound, dist(i, q)) << "bound above an unvisited point";
                }
              }
              return bound <= best;
            });
        double want = 1e300;
        for (int i = 0; i < count; ++i) want = std::min(want, dist(i, q));
        EXPECT_EQ(best, want);
        if (count == 800 && !planar) {
          EXPECT_LT(bound_checks, 40);  // it did stop early
        }
      }
    }
  }
}

TEST(SpatialHash, ManyCellsAreCoarsenedNotAllocatedWithoutBound) {
  std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1000, 1000, 1000)};
  SpatialHash h;
  h.build_points(p, 0.01, false);
  EXPECT_LE(h.cell_count(), 1024u + 8u);
  int n = 0;
  h.for_each_in_box(Vec3::Constant(999), Vec3::Constant(1001), [&](int i) { n += i == 1; });
  EXPECT_EQ(n, 1);
}

TEST(ObstacleGeometry, DistancesMatchClosedForms) {
  ObstacleState box;
  box.shape = ObstacleShape::Box;
  box.p_W = Vec3(1, 1, 1);
  box.half_extents_O = Vec3(1, 0.5, 0.25);
  // Rotated 90 deg about z: the long axis is now along y.
  box.q_WO = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  EXPECT_NEAR(distance_to_shape(box, Vec3(1, 3, 1), 1.0, false), 1.0, 1e-12);
  EXPECT_NEAR(distance_to_shape(box, Vec3(2.5, 1, 1), 1.0, false), 1.0, 1e-12);
  EXPECT_NEAR(distance_to_shape(box, Vec3(2.5, 1, 1), 2.0, false), 0.5, 1e-12);
  EXPECT_NEAR(shape_gauge(box, Vec3(2.0, 1, 1), false), 2.0, 1e-12);
  ObstacleState cyl;
  cyl.shape = ObstacleShape::Cylinder;
  cyl.half_extents_O = Vec3(0.5, 0.5, 1);
  EXPECT_NEAR(distance_to_shape(cyl, Vec3(3, 4, 3), 1.0, false), std::hypot(4.5, 2.0), 1e-12);
  EXPECT_NEAR(distance_to_shape(cyl, Vec3(3, 4, 3), 1.0, true), 4.5, 1e-12);  // z ignored
  const Vec3 c = closest_point_on_shape(cyl, Vec3(0, 2, 0.5), 1.0, false);
  EXPECT_NEAR((c - Vec3(0, 0.5, 0.5)).norm(), 0.0, 1e-12);
  ObstacleState sph;
  sph.half_extents_O = Vec3::Constant(2);
  EXPECT_NEAR(distance_to_shape(sph, Vec3(3, 4, 0), 1.0, false), 3.0, 1e-12);
  EXPECT_NEAR(shape_gauge(sph, Vec3(3, 4, 0), false), 2.5, 1e-12);
}

TEST(Metrics, OrderParameterIsTheMeanPairwiseCosine) {
  EXPECT_NEAR(order_parameter(std::vector<Vec3>{Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0.1, 0, 0)}),
              1.0, 1e-12);
  EXPECT_NEAR(order_parameter(std::vector<Vec3>{Vec3(1, 0, 0), Vec3(-3, 0, 0)}), -1.0, 1e-12);
  const double s = std::sqrt(3.0) / 2;
  EXPECT_NEAR(
      order_parameter(std::vector<Vec3>{Vec3(1, 0, 0), Vec3(-0.5, s, 0), Vec3(-0.5, -s, 0)}), -0.5,
      1e-12);
  // Zero velocities are left out: (x, y) gives cos 90 = 0.
  EXPECT_NEAR(order_parameter(std::vector<Vec3>{Vec3(1, 0, 0), Vec3::Zero(), Vec3(0, 1, 0)}), 0.0,
              1e-12);
  EXPECT_EQ(order_parameter(std::vector<Vec3>{Vec3(1, 0, 0)}), 0.0);
}

TEST(Metrics, StallDetectorJudgesProgressPerWindow) {
  StallDetector d;
  d.configure(2.0, 0.2);
  EXPECT_FALSE(d.update(0.0, 10.0));
  EXPECT_FALSE(d.update(1.9, 9.95));  // window not over yet
  EXPECT_TRUE(d.update(2.0, 9.9));    // 0.1 m in 2 s < 0.2 m
  EXPECT_TRUE(d.update(3.0, 9.0));    // the verdict holds until the next window ends
  EXPECT_FALSE(d.update(4.0, 8.0));   // 1.9 m in this window
}

}  // namespace
}  // namespace cmasim::planner
