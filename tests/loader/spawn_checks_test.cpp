// Spawn checks against the obstacles' real shapes and poses (not just bounding spheres), and
// the arena margin of exactly one bounding radius.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace cmasim {
namespace {

// One Crazyflie (bounding radius hypot(0.06, 0.0125) = 0.0613 m) starting at `start`, next to
// one static obstacle.
bool loads(const std::string& obstacle, const std::string& start) {
  Diagnostics diag;
  const auto w =
      test::load_text("duration: 1\narena: {size: [10, 10, 10]}\nobstacles:\n  - " + obstacle +
                          "\ncommunities:\n  - {name: a, model: crazyflie2, count: 1, "
                          "start: " +
                          start + ", goal: [9, 9, 9]}\n",
                      diag);
  if (!w) {
    // The only errors a failed load may have are the spawn's own.
    for (const Diagnostic& d : diag.all()) {
      const bool spawn =
          d.message.find("starts inside the obstacle at line 4") != std::string::npos ||
          d.message.find("starts are outside the arena") != std::string::npos;
      EXPECT_TRUE(spawn && d.loc.line == 6) << format_diagnostic(d);
    }
  }
  return w != nullptr;
}

TEST(SpawnChecks, RotatedBoxUsesItsOrientation) {
  // A 2 m cube at x = 5: its face is at 6, but yawed by 45 deg its edge reaches 5 + sqrt(2).
  const std::string box = "{shape: box, size: [2, 2, 2], position: [5, 5, 5], mass: 0";
  EXPECT_TRUE(loads(box + "}", "[6.3, 5, 5]"));
  EXPECT_FALSE(loads(box + ", orientation_deg: [0, 0, 45]}", "[6.3, 5, 5]"));
  EXPECT_TRUE(loads(box + ", orientation_deg: [0, 0, 45]}", "[6.5, 5, 5]"));  // 1.5 > 1.414 + r
  // Near the unrotated cube's corner the distance is to the corner, not to a face plane.
  EXPECT_TRUE(loads(box + "}", "[6.05, 6.05, 5]"));  // corner distance 0.0707 > 0.0613
}

TEST(SpawnChecks, CylinderTopAndSide) {
  const std::string cyl = "{shape: cylinder, radius: 1, height: 2, position: [5, 5, 5], mass: 0}";
  EXPECT_FALSE(loads(cyl, "[5, 5, 6.05]"));  // 5 cm above the top face: closer than r
  EXPECT_TRUE(loads(cyl, "[5, 5, 6.1]"));
  EXPECT_FALSE(loads(cyl, "[6.05, 5, 5]"));     // beside the curved side
  EXPECT_FALSE(loads(cyl, "[5.75, 5.75, 5]"));  // 1.0607 from the axis: 0.0607 < r
  EXPECT_TRUE(loads(cyl, "[5.8, 5.8, 5]"));     // 1.1314 from the axis: 0.1314 > r
}

TEST(SpawnChecks, MeshUsesItsBoundingBox) {
  // tetra.obj at scale 2 spans [0, 2]^3 in its frame: from (4, 4, 4) to (6, 6, 6).
  const std::string mesh = "{shape: mesh, file: tetra.obj, scale: 2, position: [4, 4, 4], mass: 0}";
  EXPECT_FALSE(loads(mesh, "[4.5, 4.5, 4.5]"));  // inside the tetrahedron
  // Conservative: outside the tetrahedron (x + y + z > 2 in its frame) but inside its box.
  EXPECT_FALSE(loads(mesh, "[5.2, 5.2, 4.5]"));
  EXPECT_TRUE(loads(mesh, "[6.1, 5, 5]"));
}

TEST(SpawnChecks, ArenaMarginIsTheBoundingRadius) {
  // crazyflie2 collides as a sphere of 0.0613 m.
  const double r = 0.0613;
  char ok[64], bad[64];
  std::snprintf(ok, sizeof ok, "[%.17g, 5, 5]", r + 1e-9);
  std::snprintf(bad, sizeof bad, "[%.17g, 5, 5]", r - 1e-6);
  const std::string far = "{shape: sphere, radius: 0.1, position: [9, 1, 1], mass: 0}";
  EXPECT_TRUE(loads(far, ok));
  EXPECT_FALSE(loads(far, bad));
}

}  // namespace
}  // namespace cmasim
