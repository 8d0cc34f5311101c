// A world that uses every key loads with exactly the values written, and a minimal world gets
// the documented defaults.
#include <gtest/gtest.h>

#include "cmasim/planner/config.hpp"
#include "test_util.hpp"

namespace cmasim {
namespace {

constexpr double kTol = 1e-12;

class FullWorld : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = load_world_file(test::data_path("good/full.yaml"), {}, diag_);
    ASSERT_NE(world_, nullptr) << test::dump(diag_);
  }
  Diagnostics diag_;
  std::unique_ptr<const WorldSpec> world_;
};

TEST_F(FullWorld, TopLevel) {
  const WorldSpec& w = *world_;
  EXPECT_EQ(w.name, "full");
  EXPECT_EQ(w.file, test::data_path("good/full.yaml"));
  EXPECT_EQ(w.seed, 42u);
  EXPECT_DOUBLE_EQ(w.duration, 12.5);
  EXPECT_DOUBLE_EQ(w.physics.rate_hz, 480.0);
  EXPECT_EQ(w.physics.gravity_W, Vec3(0, 0, -9.8));
  EXPECT_EQ(w.physics.loc.line, 5);
  EXPECT_EQ(w.arena.size, Vec3(20, 10, 6));
  EXPECT_DOUBLE_EQ(w.arena.restitution, 0.9);
  EXPECT_DOUBLE_EQ(w.arena.friction, 0.1);
  EXPECT_DOUBLE_EQ(w.record.rate_hz, 30.0);
  EXPECT_EQ(w.render.width, 320);
  EXPECT_EQ(w.render.height, 240);
  EXPECT_DOUBLE_EQ(w.render.fps, 25.0);
  ASSERT_EQ(w.render.cameras.size(), 2u);
  EXPECT_EQ(w.render.cameras[0].name, "side");
  EXPECT_EQ(w.render.cameras[0].position_W, Vec3(10, -5, 3));
  EXPECT_EQ(w.render.cameras[0].look_at_W, Vec3(10, 5, 3));
  EXPECT_DOUBLE_EQ(w.render.cameras[0].fov_deg, 50.0);
  EXPECT_DOUBLE_EQ(w.render.cameras[1].fov_deg, 60.0);  // default
  EXPECT_EQ(w.render.cameras[1].loc.line, 41);
}

TEST_F(FullWorld, FixedObstacles) {
  const WorldSpec& w = *world_;
  ASSERT_EQ(w.obstacles.size(), 11u);  // 4 fixed, 6 random in place, 1 fixed
  const ObstacleSpec& s = w.obstacles[0];
  EXPECT_EQ(s.shape, ShapeKind::Sphere);
  EXPECT_DOUBLE_EQ(s.radius, 0.5);
  EXPECT_EQ(s.p_WO, Vec3(6, 5, 3));
  EXPECT_EQ(s.v_WO_W, Vec3(1.5, 0, 0));
  EXPECT_DOUBLE_EQ(s.mass, 2.0);
  EXPECT_FALSE(s.gravity);
  EXPECT_DOUBLE_EQ(s.restitution, 1.0);
  EXPECT_DOUBLE_EQ(s.friction, 0.0);
  EXPECT_FALSE(s.from_random);
  EXPECT_EQ(s.loc.line, 8);
  EXPECT_EQ(s.loc.column, 5);

  const ObstacleSpec& b = w.obstacles[1];
  EXPECT_EQ(b.shape, ShapeKind::Box);
  EXPECT_EQ(b.size, Vec3(1, 2, 3));
  // yaw 90 deg: the box's x axis points along world y.
  EXPECT_LT((b.q_WO * Vec3::UnitX() - Vec3::UnitY()).norm(), kTol);
  EXPECT_LT((b.q_WO * Vec3::UnitZ() - Vec3::UnitZ()).norm(), kTol);
  EXPECT_EQ(b.w_WO_W, Vec3(0, 0, 0.5));
  EXPECT_DOUBLE_EQ(b.mass, 1.0);  // default
  EXPECT_TRUE(b.gravity);
  EXPECT_DOUBLE_EQ(b.restitution, 0.5);
  EXPECT_DOUBLE_EQ(b.friction, 0.3);

  const ObstacleSpec& c = w.obstacles[2];
  EXPECT_EQ(c.shape, ShapeKind::Cylinder);
  EXPECT_DOUBLE_EQ(c.radius, 0.3);
  EXPECT_DOUBLE_EQ(c.height, 2.0);
  EXPECT_DOUBLE_EQ(c.mass, 0.0);
  EXPECT_TRUE(c.q_WO.isApprox(Quat::Identity()));

  const ObstacleSpec& m = w.obstacles[3];
  EXPECT_EQ(m.shape, ShapeKind::Mesh);
  ASSERT_GE(m.mesh, 0);
  const MeshData& mesh = w.meshes[m.mesh];
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_DOUBLE_EQ(mesh.scale, 2.0);
  EXPECT_EQ(mesh.aabb_min, Vec3(0, 0, 0));
  EXPECT_EQ(mesh.aabb_max, Vec3(2, 2, 2));  // unit tetrahedron times scale 2
  // `./tetra.obj` with scale 2 is the same mesh, loaded once.
  EXPECT_EQ(w.obstacles[10].mesh, m.mesh);
  EXPECT_EQ(w.obstacles[10].p_WO, Vec3(2, 8, 2));
  // tetra at 2 (obstacles), tetra at 0.1 (tiny model), quadrotor (crazyflie2).
  EXPECT_EQ(w.meshes.size(), 3u);
}

TEST_F(FullWorld, RandomBlockExpandedInPlace) {
  const WorldSpec& w = *world_;
  for (int i = 4; i < 10; ++i) {
    const ObstacleSpec& o = w.obstacles[i];
    SCOPED_TRACE(i);
    EXPECT_TRUE(o.from_random);
    EXPECT_EQ(o.shape, ShapeKind::Box);
    EXPECT_EQ(o.loc.line, 13);
    EXPECT_EQ(o.loc.column, 14);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(o.size[k], 0.2);
      EXPECT_LE(o.size[k], 0.4);
    }
    EXPECT_GE(o.mass, 1.0);
    EXPECT_LE(o.mass, 3.0);
    EXPECT_GE(o.v_WO_W.norm(), 0.5 - 1e-12);
    EXPECT_LE(o.v_WO_W.norm(), 1.0 + 1e-12);
    // Wholly inside the region [[10, 5, 1], [20, 10, 5]].
    const Vec3 lo = o.p_WO - 0.5 * o.size, hi = o.p_WO + 0.5 * o.size;
    EXPECT_TRUE((lo.array() >= Vec3(10, 5, 1).array()).all()) << lo.transpose();
    EXPECT_TRUE((hi.array() <= Vec3(20, 10, 5).array()).all()) << hi.transpose();
  }
  EXPECT_FALSE(w.obstacles[10].from_random);
}

TEST_F(FullWorld, ModelsLoadedOnce) {
  const WorldSpec& w = *world_;
  ASSERT_EQ(w.models.size(), 2u);
  EXPECT_EQ(w.models[0].name, "crazyflie2");
  EXPECT_EQ(w.models[0].file, "<builtin>/crazyflie2.yaml");
  const VehicleModel& t = w.models[1];
  EXPECT_EQ(t.name, "tiny");
  EXPECT_EQ(t.file, test::data_path("good/tiny_quad.yaml"));
  EXPECT_DOUBLE_EQ(t.mass, 0.5);
  EXPECT_EQ(t.inertia_B, Vec3(0.002, 0.002, 0.003));
  EXPECT_DOUBLE_EQ(t.arm_length, 0.1);
  ASSERT_EQ(t.rotors.size(), 4u);
  EXPECT_EQ(t.rotors[0].p_B, Vec3(0.0707, -0.0707, 0));
  EXPECT_EQ(t.rotors[0].spin, -1);
  EXPECT_EQ(t.rotors[1].spin, 1);
  EXPECT_DOUBLE_EQ(t.kf, 1.0e-7);
  EXPECT_DOUBLE_EQ(t.km, 1.6e-9);
  EXPECT_DOUBLE_EQ(t.max_rpm, 10000);
  EXPECT_DOUBLE_EQ(t.motor_tau, 0.025);
  EXPECT_EQ(t.drag, Vec3(0.01, 0.01, 0.02));
  EXPECT_EQ(t.collision, CollisionKind::Box);
  EXPECT_EQ(t.collision_size, Vec3(0.3, 0.4, 0.12));
  EXPECT_DOUBLE_EQ(t.restitution, 0.25);
  EXPECT_DOUBLE_EQ(t.friction, 0.75);
  EXPECT_DOUBLE_EQ(w.models[0].restitution, 0.5);  // the documented defaults
  EXPECT_DOUBLE_EQ(w.models[0].friction, 0.5);
  ASSERT_GE(t.mesh, 0);
  EXPECT_DOUBLE_EQ(w.meshes[t.mesh].scale, 0.1);
  EXPECT_DOUBLE_EQ(t.gains.kp_velocity_xy, 3.0);
  EXPECT_DOUBLE_EQ(t.gains.kp_velocity_z, 4.0);
  EXPECT_DOUBLE_EQ(t.gains.ki_velocity, 0.2);
  EXPECT_DOUBLE_EQ(t.gains.max_tilt_deg, 25.0);
  EXPECT_DOUBLE_EQ(t.gains.max_accel, 4.0);
  EXPECT_EQ(t.gains.kp_attitude, Vec3(9, 9, 4));
  EXPECT_EQ(t.gains.kp_rate, Vec3(35, 35, 18));
  EXPECT_DOUBLE_EQ(t.gains.max_rate, 7.0);
}

TEST_F(FullWorld, CommunitiesAndDrones) {
  const WorldSpec& w = *world_;
  ASSERT_EQ(w.communities.size(), 3u);
  const CommunitySpec& a = w.communities[0];
  EXPECT_EQ(a.name, "alpha");
  EXPECT_EQ(a.model, 0);
  EXPECT_EQ(a.count, 5);
  EXPECT_DOUBLE_EQ(a.tolerance, 0.3);
  EXPECT_EQ(a.formation, Formation::Grid);
  EXPECT_EQ(w.communities[1].model, 1);
  EXPECT_EQ(w.communities[1].formation, Formation::None);
  EXPECT_DOUBLE_EQ(w.communities[1].tolerance, 0.25);  // default
  EXPECT_EQ(w.communities[2].model, 0);

  ASSERT_EQ(w.drones.size(), 8u);
  // alpha: 5 members on ceil(sqrt(5)) = 3 columns of pitch 0.4; goals keep the offsets.
  const Vec3 offsets[5] = {{0, 0, 0}, {0.4, 0, 0}, {0.8, 0, 0}, {0, 0.4, 0}, {0.4, 0.4, 0}};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(w.drones[i].community, 0);
    EXPECT_LT((w.drones[i].start_W - (Vec3(1, 1, 1) + offsets[i])).norm(), kTol) << i;
    EXPECT_LT((w.drones[i].goal_W - (Vec3(15, 8, 4) + offsets[i])).norm(), kTol) << i;
  }
  // beta: formation none, every member seeks the same point; spacing 0.6 on 2 columns.
  EXPECT_EQ(w.drones[5].community, 1);
  EXPECT_EQ(w.drones[5].model, 1);
  EXPECT_EQ(w.drones[5].start_W, Vec3(1, 8, 4));
  EXPECT_LT((w.drones[6].start_W - Vec3(1.6, 8, 4)).norm(), kTol);
  EXPECT_EQ(w.drones[5].goal_W, Vec3(10, 2, 2));
  EXPECT_EQ(w.drones[6].goal_W, Vec3(10, 2, 2));
  EXPECT_EQ(w.drones[7].community, 2);
  EXPECT_EQ(w.drones[7].loc.line, w.communities[2].loc.line);
}

TEST_F(FullWorld, PlannerOverrides) {
  using planner::PlannerType;
  const WorldSpec& w = *world_;
  EXPECT_EQ(w.planner.type, PlannerType::Cma);
  EXPECT_DOUBLE_EQ(w.planner.vmax, 1.5);
  EXPECT_DOUBLE_EQ(w.planner.allowance, 0.7);
  EXPECT_DOUBLE_EQ(w.planner.weights.separation, 2.0);
  EXPECT_DOUBLE_EQ(w.planner.weights.goal, 1.0);
  // alpha: the world's planner.
  EXPECT_DOUBLE_EQ(w.communities[0].planner.vmax, 1.5);
  EXPECT_EQ(w.communities[0].planner_loc.line, 33);
  // beta: same type, so it starts from the world's config and changes two keys.
  const planner::PlannerConfig& b = w.communities[1].planner;
  EXPECT_EQ(b.type, PlannerType::Cma);
  EXPECT_DOUBLE_EQ(b.vmax, 2.5);
  EXPECT_DOUBLE_EQ(b.weights.goal, 3.0);
  EXPECT_DOUBLE_EQ(b.weights.separation, 2.0);
  EXPECT_DOUBLE_EQ(b.allowance, 0.7);
  EXPECT_EQ(w.communities[1].planner_loc.line, 26);
  // gamma: another type, so it starts from cma-paper's defaults.
  const planner::PlannerConfig& g = w.communities[2].planner;
  const planner::PlannerConfig paper = planner::default_planner_config(PlannerType::CmaPaper);
  EXPECT_EQ(g.type, PlannerType::CmaPaper);
  EXPECT_DOUBLE_EQ(g.rate, 24.0);
  EXPECT_DOUBLE_EQ(g.vmax, paper.vmax);
  EXPECT_DOUBLE_EQ(g.allowance, paper.allowance);
  EXPECT_DOUBLE_EQ(g.weights.separation, paper.weights.separation);
  EXPECT_EQ(g.real_bodies, paper.real_bodies);
}

TEST_F(FullWorld, NoWarnings) {
  for (const Diagnostic& d : diag_.all()) ADD_FAILURE() << format_diagnostic(d);
}

TEST(MinimalWorld, Defaults) {
  Diagnostics diag;
  const auto w = load_world_file(test::data_path("good/minimal.yaml"), {}, diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  EXPECT_TRUE(diag.all().empty()) << test::dump(diag);
  EXPECT_EQ(w->name, "minimal");  // the file's stem
  EXPECT_EQ(w->seed, 0u);
  EXPECT_DOUBLE_EQ(w->duration, 5.0);
  EXPECT_DOUBLE_EQ(w->physics.rate_hz, 240.0);
  EXPECT_EQ(w->physics.gravity_W, Vec3(0, 0, -9.81));
  EXPECT_EQ(w->arena.size, Vec3(4, 3, 2));
  EXPECT_DOUBLE_EQ(w->arena.restitution, 1.0);
  EXPECT_DOUBLE_EQ(w->arena.friction, 0.0);
  EXPECT_TRUE(w->obstacles.empty());
  EXPECT_TRUE(w->communities.empty());
  EXPECT_TRUE(w->drones.empty());
  EXPECT_TRUE(w->meshes.empty());
  EXPECT_EQ(w->planner.type, planner::PlannerType::Straight);
  const planner::PlannerConfig def =
      planner::default_planner_config(planner::PlannerType::Straight);
  for (const planner::ParamDesc& p : planner::planner_params())
    EXPECT_EQ(p.get(w->planner), p.get(def)) << p.key;
  EXPECT_DOUBLE_EQ(w->record.rate_hz, 60.0);
  EXPECT_EQ(w->render.width, 640);
  EXPECT_EQ(w->render.height, 480);
  EXPECT_DOUBLE_EQ(w->render.fps, 30.0);
  EXPECT_TRUE(w->render.cameras.empty());
  EXPECT_EQ(w->base_dir, test::data_path("good"));
}

TEST(LoadOptions, OverrideSeedAndDuration) {
  Diagnostics diag;
  LoadOptions opt;
  opt.seed = 99;
  opt.duration = 3.5;
  const auto w = load_world_file(test::data_path("good/full.yaml"), opt, diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  EXPECT_EQ(w->seed, 99u);
  EXPECT_DOUBLE_EQ(w->duration, 3.5);
}

TEST(LoadOptions, DurationOverrideMakesTheKeyOptional) {
  Diagnostics diag;
  LoadOptions opt;
  opt.duration = 2.0;
  const auto w = test::load_text("arena: {size: [4, 4, 4]}\n", diag, opt);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  EXPECT_DOUBLE_EQ(w->duration, 2.0);
  opt.duration = -1.0;
  Diagnostics diag2;
  EXPECT_EQ(test::load_text("arena: {size: [4, 4, 4]}\n", diag2, opt), nullptr);
}

TEST(LoadWorldFile, MissingFileIsAnError) {
  Diagnostics diag;
  EXPECT_EQ(load_world_file(test::data_path("good/does_not_exist.yaml"), {}, diag), nullptr);
  ASSERT_EQ(diag.error_count(), 1);
  EXPECT_NE(diag.all()[0].message.find("not found (no such file)"), std::string::npos);
}

TEST(LoadWorldFile, DirectoryIsAnError) {
  Diagnostics diag;
  EXPECT_EQ(load_world_file(test::data_path("good"), {}, diag), nullptr);
  ASSERT_EQ(diag.error_count(), 1);
  EXPECT_NE(diag.all()[0].message.find("is a directory, not a file"), std::string::npos);
}

}  // namespace
}  // namespace cmasim
