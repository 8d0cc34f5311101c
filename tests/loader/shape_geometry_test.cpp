// The derived geometry the loader stores in every ObstacleSpec, and the one signed-distance
// function, against closed forms: one test per shape. Tolerances: 1e-12 relative (a few ulps
// of the arithmetic), except where the closed form is the same arithmetic (then exact).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cmasim/spec/shape_geometry.hpp"
#include "test_util.hpp"

namespace cmasim {
namespace {

constexpr double kTol = 1e-12;

// Loads a world whose only obstacle is `obstacle` (a flow map) and returns that obstacle.
ObstacleSpec load_obstacle(const std::string& obstacle, std::vector<MeshData>* meshes = nullptr) {
  const std::string yaml =
      "duration: 1\narena: {size: [20, 20, 20]}\nobstacles:\n  - " + obstacle + "\n";
  Diagnostics diag;
  auto w = test::load_text(yaml, diag);
  EXPECT_TRUE(w) << test::dump(diag);
  if (!w) return {};
  EXPECT_EQ(w->obstacles.size(), 1u);
  if (meshes) *meshes = w->meshes;
  return w->obstacles.at(0);
}

TEST(ShapeGeometry, Sphere) {
  const ObstacleSpec o = load_obstacle("{shape: sphere, radius: 0.7, position: [5, 5, 5]}");
  const ShapeGeometry& g = o.geometry;
  EXPECT_EQ(g.bounding_radius, 0.7);
  EXPECT_EQ(g.half_extents_O, Vec3::Constant(0.7));
  EXPECT_EQ(g.box_centre_O, Vec3::Zero());
  EXPECT_EQ(g.box_half_O, Vec3::Constant(0.7));
  EXPECT_EQ(g.smallest_half_extent, 0.7);
  // |p| - r in every direction, inside and out.
  EXPECT_NEAR(signed_distance_O(o, Vec3::Zero()), -0.7, kTol);
  EXPECT_NEAR(signed_distance_O(o, Vec3(0.3, -0.4, 0.0)), 0.5 - 0.7, kTol);
  EXPECT_NEAR(signed_distance_O(o, Vec3(2.0, 3.0, 6.0)), 7.0 - 0.7, kTol);
  EXPECT_EQ(world_half_extents(o, Quat(Eigen::AngleAxisd(0.4, Vec3::UnitX()))),
            Vec3::Constant(0.7));
  EXPECT_EQ(planner_shape(o.shape), planner::ObstacleShape::Sphere);
}

TEST(ShapeGeometry, Box) {
  const ObstacleSpec o = load_obstacle(
      "{shape: box, size: [2, 4, 6], position: [5, 5, 5], orientation_deg: [0, 0, 90]}");
  const ShapeGeometry& g = o.geometry;
  EXPECT_NEAR(g.bounding_radius, std::sqrt(1.0 + 4.0 + 9.0), kTol);
  EXPECT_EQ(g.half_extents_O, Vec3(1, 2, 3));
  EXPECT_EQ(g.box_centre_O, Vec3::Zero());
  EXPECT_EQ(g.box_half_O, Vec3(1, 2, 3));
  EXPECT_EQ(g.smallest_half_extent, 1.0);
  // Inside: minus the distance to the nearest face; outside a face, an edge and a corner.
  EXPECT_NEAR(signed_distance_O(o, Vec3::Zero()), -1.0, kTol);
  EXPECT_NEAR(signed_distance_O(o, Vec3(0.5, 1.9, 0.0)), -0.1, kTol);
  EXPECT_NEAR(signed_distance_O(o, Vec3(1.5, 0.0, 0.0)), 0.5, kTol);
  EXPECT_NEAR(signed_distance_O(o, Vec3(4.0, 6.0, 0.0)), 5.0, kTol);                // 3-4-5 edge
  EXPECT_NEAR(signed_distance_O(o, Vec3(-2.0, -4.0, -5.0)), std::sqrt(9.0), kTol);  // 1,2,2
  // The world frame: rotated 90 degrees about z, the box spans 4 by 2 by 6 in W.
  const Vec3 h_W = world_half_extents(o, o.q_WO);
  EXPECT_NEAR(h_W.x(), 2.0, kTol);
  EXPECT_NEAR(h_W.y(), 1.0, kTol);
  EXPECT_NEAR(h_W.z(), 3.0, kTol);
  EXPECT_NEAR(signed_distance_W(o, o.p_WO, o.q_WO, o.p_WO + Vec3(3.0, 0.0, 0.0)), 1.0, kTol);
  EXPECT_EQ(planner_shape(o.shape), planner::ObstacleShape::Box);
}

TEST(ShapeGeometry, Cylinder) {
  const ObstacleSpec o =
      load_obstacle("{shape: cylinder, radius: 0.3, height: 0.8, position: [5, 5, 5]}");
  const ShapeGeometry& g = o.geometry;
  // sqrt(r^2 + (h/2)^2), with sqrt (IEEE-exact), the same bits on every machine.
  EXPECT_EQ(g.bounding_radius, std::sqrt(0.3 * 0.3 + 0.25 * 0.8 * 0.8));
  EXPECT_NEAR(g.bounding_radius, 0.5, kTol);
  EXPECT_EQ(g.half_extents_O, Vec3(0.3, 0.3, 0.4));
  EXPECT_EQ(g.box_half_O, Vec3(0.3, 0.3, 0.4));
  EXPECT_EQ(g.smallest_half_extent, 0.3);
  EXPECT_NEAR(signed_distance_O(o, Vec3::Zero()), -0.3, kTol);              // axis
  EXPECT_NEAR(signed_distance_O(o, Vec3(0.0, 0.0, 0.35)), -0.05, kTol);     // near a cap
  EXPECT_NEAR(signed_distance_O(o, Vec3(0.6, 0.8, 0.0)), 1.0 - 0.3, kTol);  // beside
  EXPECT_NEAR(signed_distance_O(o, Vec3(0.1, 0.0, 1.4)), 1.0, kTol);        // above
  EXPECT_NEAR(signed_distance_O(o, Vec3(0.0, 0.6, -0.8)), std::hypot(0.3, 0.4), kTol);  // rim
  EXPECT_EQ(planner_shape(o.shape), planner::ObstacleShape::Cylinder);
}

TEST(ShapeGeometry, Mesh) {
  // tetra.obj: the unit right tetrahedron (0, e_x, e_y, e_z), here at scale 2.
  std::vector<MeshData> meshes;
  const ObstacleSpec o =
      load_obstacle("{shape: mesh, file: tetra.obj, scale: 2, position: [5, 5, 5]}", &meshes);
  const ShapeGeometry& g = o.geometry;
  EXPECT_EQ(g.bounding_radius, 2.0);  // the farthest vertex, not the box corner (2 sqrt 3)
  EXPECT_EQ(g.half_extents_O, Vec3::Constant(2.0));  // the box about the origin holding it
  EXPECT_EQ(g.box_centre_O, Vec3::Constant(1.0));
  EXPECT_EQ(g.box_half_O, Vec3::Constant(1.0));
  EXPECT_EQ(g.smallest_half_extent, 1.0);
  EXPECT_EQ(derive_shape_geometry(o, meshes).bounding_radius, g.bounding_radius);
  // Above the top vertex (0, 0, 2): the box gives 3, the sphere 3 too; the tetrahedron 3.
  EXPECT_NEAR(signed_distance_O(o, Vec3(0, 0, 5)), 3.0, kTol);
  // Off the box's far corner (2, 2, 2) + (1, 1, 1): the box says sqrt 3, the sphere about the
  // origin |(3, 3, 3)| - 2 = 3 sqrt 3 - 2, the larger; the tetrahedron is farther still
  // (its nearest point is on the face x + y + z = 2: distance (9 - 2) / sqrt 3).
  const Vec3 p(3, 3, 3);
  const double d = signed_distance_O(o, p);
  EXPECT_NEAR(d, 3.0 * std::sqrt(3.0) - 2.0, kTol);
  EXPECT_LE(d, 7.0 / std::sqrt(3.0));
  // Inside the box and the sphere: negative, and never below minus the box's half size.
  EXPECT_LT(signed_distance_O(o, Vec3(0.2, 0.2, 0.2)), 0.0);
  EXPECT_EQ(world_half_extents(o, o.q_WO), Vec3::Constant(2.0));
  EXPECT_EQ(planner_shape(o.shape), planner::ObstacleShape::Box);
}

TEST(ShapeGeometry, RandomObstaclesCarryTheirGeometry) {
  Diagnostics diag;
  auto w = test::load_text(
      "duration: 1\narena: {size: [20, 20, 20]}\nobstacles:\n"
      "  - {random: {count: 20, shape: cylinder, radius: [0.1, 0.4], height: [0.2, 1.0]}}\n"
      "  - {random: {count: 20, shape: box, size: [0.1, 0.9]}}\n",
      diag);
  ASSERT_TRUE(w) << test::dump(diag);
  ASSERT_EQ(w->obstacles.size(), 40u);
  for (const ObstacleSpec& o : w->obstacles) {
    const ShapeGeometry expected = derive_shape_geometry(o, w->meshes);
    EXPECT_EQ(o.geometry.bounding_radius, expected.bounding_radius);
    EXPECT_EQ(o.geometry.half_extents_O, expected.half_extents_O);
    EXPECT_GT(o.geometry.bounding_radius, 0.0);
  }
}

}  // namespace
}  // namespace cmasim
