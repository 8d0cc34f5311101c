// Vehicle models: closed forms of bounding_radius() and hover_rpm(), the shipped models'
// values, loading once per world, and validation in the model file's own name.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"

namespace cmasim {
namespace {

TEST(VehicleModel, BoundingRadiusClosedForms) {
  VehicleModel m;
  m.collision = CollisionKind::Cylinder;
  m.collision_radius = 0.3;
  m.collision_height = 0.8;
  EXPECT_DOUBLE_EQ(m.bounding_radius(), 0.5);  // 3-4-5: hypot(0.3, 0.4)
  m.collision = CollisionKind::Sphere;
  EXPECT_DOUBLE_EQ(m.bounding_radius(), 0.3);
  m.collision = CollisionKind::Box;
  m.collision_size = Vec3(2.0, 3.0, 6.0);  // half diagonal 0.5 * 7
  EXPECT_DOUBLE_EQ(m.bounding_radius(), 3.5);
}

TEST(VehicleModel, HoverRpmCarriesTheWeight) {
  VehicleModel m;
  m.mass = 1.0;
  m.kf = 9.81e-8;
  m.rotors.resize(4);
  // n kf rpm^2 = m g  ->  rpm = sqrt(1 * 9.81 / (4 * 9.81e-8)) = 5000.
  EXPECT_NEAR(m.hover_rpm(9.81), 5000.0, 1e-9);
  const double rpm = m.hover_rpm(3.0);
  EXPECT_NEAR(4 * m.kf * rpm * rpm, m.mass * 3.0, 1e-12);
  EXPECT_EQ(m.hover_rpm(0.0), 0.0);  // no gravity: nothing to carry
}

TEST(ShippedModels, LoadWithTheirFileValues) {
  Diagnostics diag;
  const auto w = test::load_text(
      "duration: 1\narena: {size: [10, 10, 10]}\ncommunities:\n"
      "  - {name: a, model: crazyflie2, count: 2, start: [1, 1, 1], goal: [5, 5, 5]}\n"
      "  - {name: b, model: quad1kg, count: 2, start: [1, 5, 2], spacing: 1, goal: [5, 8, 5]}\n"
      "  - {name: c, model: crazyflie2, count: 2, start: [1, 3, 1], goal: [5, 3, 5]}\n",
      diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  ASSERT_EQ(w->models.size(), 2u);  // crazyflie2 loaded once for a and c
  EXPECT_EQ(w->communities[0].model, w->communities[2].model);
  const VehicleModel& cf = w->models[w->communities[0].model];
  EXPECT_EQ(cf.name, "crazyflie2");
  EXPECT_DOUBLE_EQ(cf.mass, 0.027);
  EXPECT_EQ(cf.inertia_B, Vec3(1.4e-5, 1.4e-5, 2.17e-5));
  ASSERT_EQ(cf.rotors.size(), 4u);
  EXPECT_EQ(cf.rotors[0].p_B, Vec3(0.028072, -0.028072, 0));
  EXPECT_EQ(cf.rotors[0].spin, -1);
  EXPECT_DOUBLE_EQ(cf.kf, 3.16e-10);
  EXPECT_DOUBLE_EQ(cf.max_rpm, 21714);
  // The sphere enclosing the 6 cm propeller circle and the 2.5 cm body height.
  EXPECT_EQ(cf.collision, CollisionKind::Sphere);
  EXPECT_DOUBLE_EQ(cf.collision_radius, 0.0613);
  EXPECT_DOUBLE_EQ(cf.bounding_radius(), 0.0613);
  EXPECT_NEAR(cf.bounding_radius(), std::hypot(0.06, 0.0125), 1e-4);
  // The file says max_rpm gives a thrust-to-weight ratio of 2.25.
  const double ratio = 4 * cf.kf * cf.max_rpm * cf.max_rpm / (cf.mass * 9.81);
  EXPECT_NEAR(ratio, 2.25, 1e-3);
  ASSERT_GE(cf.mesh, 0);
  EXPECT_FALSE(w->meshes[cf.mesh].triangles.empty());
  const VehicleModel& q = w->models[w->communities[1].model];
  EXPECT_EQ(q.name, "quad1kg");
  EXPECT_NEAR(q.hover_rpm(9.81), 5000.0, 1e-6);  // as its file says
}

// A shipped model is parsed once per process and copied into every later world: the copy, its
// mesh and the mesh's index must be what a first parse gives, also when an obstacle of the
// world uses the same mesh file before the model does.
TEST(ShippedModels, EveryWorldGetsTheSameModelAndItsOwnMeshIndex) {
  const std::string drones =
      "communities:\n  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [5, 5, "
      "5]}\n";
  Diagnostics d1, d2, d3;
  const auto first = test::load_text("duration: 1\narena: {size: [10, 10, 10]}\n" + drones, d1);
  const auto second = test::load_text("duration: 1\narena: {size: [10, 10, 10]}\n" + drones, d2);
  // The obstacle reads the model's mesh file first, at the model's scale.
  const auto shared = test::load_text(
      "duration: 1\narena: {size: [10, 10, 10]}\nobstacles:\n"
      "  - {shape: mesh, file: <builtin>/models/meshes/quadrotor.obj, scale: 0.06, position: [8, "
      "8, "
      "8]}\n" +
          drones,
      d3);
  ASSERT_NE(first, nullptr) << test::dump(d1);
  ASSERT_NE(second, nullptr) << test::dump(d2);
  ASSERT_NE(shared, nullptr) << test::dump(d3);
  const VehicleModel& a = first->models.at(0);
  const VehicleModel& b = second->models.at(0);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia_B, b.inertia_B);
  EXPECT_EQ(a.rotors.size(), b.rotors.size());
  EXPECT_EQ(a.collision_radius, b.collision_radius);
  ASSERT_GE(a.mesh, 0);
  ASSERT_EQ(a.mesh, b.mesh);
  EXPECT_EQ(first->meshes[a.mesh].path, second->meshes[b.mesh].path);
  EXPECT_EQ(first->meshes[a.mesh].vertices, second->meshes[b.mesh].vertices);
  EXPECT_EQ(first->meshes[a.mesh].triangles, second->meshes[b.mesh].triangles);
  // One mesh in the shared world, used by both the obstacle and the model.
  ASSERT_EQ(shared->meshes.size(), 1u) << shared->meshes.size();
  EXPECT_EQ(shared->models.at(0).mesh, 0);
  EXPECT_EQ(shared->obstacles.at(0).mesh, 0);
  EXPECT_EQ(shared->meshes[0].vertices, first->meshes[a.mesh].vertices);
}

TEST(ModelFiles, ProblemsAreReportedInTheModelFileAllAtOnce) {
  Diagnostics diag;
  const auto w = load_world_file(test::data_path("bad/community_bad_model_file.yaml"), {}, diag);
  EXPECT_EQ(w, nullptr);
  const std::string model = test::data_path("bad/models/broken_model.yaml");
  int in_model = 0;
  for (const Diagnostic& d : diag.all())
    if (d.severity == Severity::Error) {
      EXPECT_EQ(d.loc.file, model) << d.message;
      ++in_model;
    }
  // mass, rotor count (the bad spin is not reached: the rotor list is refused as a whole).
  EXPECT_EQ(in_model, 2) << test::dump(diag);
  // A note in the world file points at the use.
  bool note = false;
  for (const Diagnostic& d : diag.all())
    note = note || (d.severity == Severity::Note && d.loc.line == 5 &&
                    d.loc.file == test::data_path("bad/community_bad_model_file.yaml"));
  EXPECT_TRUE(note) << test::dump(diag);
}

TEST(ModelFiles, ModelRenderMeshResolvesAgainstTheModelFile) {
  Diagnostics diag;
  const auto w = test::load_text(
      "duration: 1\narena: {size: [10, 10, 10]}\ncommunities:\n"
      "  - {name: a, model: tiny_quad.yaml, count: 1, start: [1, 1, 1], goal: [5, 5, 5]}\n",
      diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  ASSERT_EQ(w->meshes.size(), 1u);
  EXPECT_EQ(w->meshes[0].path, test::data_path("good/tetra.obj"));
  EXPECT_EQ(w->meshes[0].aabb_max, Vec3(0.1, 0.1, 0.1));
}

TEST(Meshes, QuadsAreTriangulated) {
  Diagnostics diag;
  const auto w = test::load_text(
      "duration: 1\narena: {size: [10, 10, 10]}\n"
      "obstacles: [{shape: mesh, file: quad.obj, scale: 0.5, position: [5, 5, 5], mass: 0}]\n",
      diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  ASSERT_EQ(w->meshes.size(), 1u);
  EXPECT_EQ(w->meshes[0].triangles.size(), 2u);
  EXPECT_EQ(w->meshes[0].vertices.size(), 4u);
  EXPECT_EQ(w->meshes[0].aabb_min, Vec3(-0.5, -0.5, 0));
  EXPECT_EQ(w->meshes[0].aabb_max, Vec3(0.5, 0.5, 0));
}

}  // namespace
}  // namespace cmasim
