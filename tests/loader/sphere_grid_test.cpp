// SphereGrid against brute force: every overlap is found, whatever the mix of sizes, and the
// work counter grows with the queries.
#include "loader/sphere_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "cmasim/spec/rng.hpp"

namespace cmasim::loader {
namespace {

struct Sphere {
  Vec3 c;
  double r;
};

bool overlaps(const Sphere& a, const Vec3& c, double r) {
  const double d = a.r + r;
  return (a.c - c).squaredNorm() < d * d;
}

// Radii spread over five orders of magnitude (log-uniform), some far outside the box.
std::vector<Sphere> mixed_spheres(Xoshiro256& rng, int n) {
  std::vector<Sphere> out;
  for (int i = 0; i < n; ++i) {
    const double r = std::pow(10.0, rng.uniform(-3.0, 1.5));
    const double span = i % 50 == 0 ? 1e4 : 100.0;  // a few very far away
    out.push_back(
        {Vec3(rng.uniform(-span, span), rng.uniform(-span, span), rng.uniform(0, 100)), r});
  }
  return out;
}

TEST(SphereGrid, FindsExactlyTheOverlapsOfBruteForce) {
  Xoshiro256 rng(42, 1);
  const std::vector<Sphere> spheres = mixed_spheres(rng, 1500);
  SphereGrid grid(0.01);
  for (std::size_t i = 0; i < spheres.size(); ++i)
    grid.add(spheres[i].c, spheres[i].r, static_cast<int>(i));
  int queries_with_hits = 0;
  for (int q = 0; q < 1500; ++q) {
    const Vec3 c(rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(0, 100));
    const double r = std::pow(10.0, rng.uniform(-3.0, 1.5));
    std::vector<int> want, got;
    for (std::size_t i = 0; i < spheres.size(); ++i)
      if (overlaps(spheres[i], c, r)) want.push_back(static_cast<int>(i));
    grid.any_overlap(c, r, [&](int index) {
      got.push_back(grid.id(index));
      return false;  // keep going: collect every overlap
    });
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, want) << "query " << q;
    EXPECT_EQ(grid.find_overlap(c, r) >= 0, !want.empty());
    queries_with_hits += !want.empty();
  }
  EXPECT_GT(queries_with_hits, 100);  // the test exercises hits, not only misses
  EXPECT_GT(grid.work(), 0u);
}

TEST(SphereGrid, TinySpheresAmongHugeOnesStayCheap) {
  // 20 000 spheres of 1 mm packed in a 1 m box, plus one 50 m sphere far away: a query checks a
  // few cells per level instead of every sphere.
  Xoshiro256 rng(7, 2);
  SphereGrid grid(0.002);
  for (int i = 0; i < 20000; ++i)
    grid.add(Vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)), 0.001, i);
  grid.add(Vec3(500, 500, 500), 50.0, -1);
  const std::uint64_t before = grid.work();
  for (int q = 0; q < 1000; ++q)
    grid.find_overlap(Vec3(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)), 0.001);
  const double per_query = static_cast<double>(grid.work() - before) / 1000.0;
  EXPECT_LT(per_query, 100.0);  // 27 cells + a few spheres at level 0, 1 sphere at the top
}

}  // namespace
}  // namespace cmasim::loader
