// The caster against closed forms: a flat floor, each analytic shape at known poses (whole
// images against the references in reference.cpp), bodies across the camera's plane, drones
// and meshes. Tolerances: depths agree to 5e-7 relative (float storage rounds to 6e-8), and a
// pixel may disagree only where its ray passes within 1 um of an edge or outline.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>

#include "caster_checks.hpp"
#include "test_scenes.hpp"

namespace cmasim::perception {
namespace {

using namespace pinhole;

using render::test::initial_state;
using test::check_image;
using test::ImageCheck;
using test::RefHit;

Eigen::Isometry3d pose(const Vec3& p, const Quat& q = Quat::Identity()) {
  return test::pose(p, q);
}

ObstacleSpec sphere(const Vec3& p, double r) {
  ObstacleSpec o;
  o.shape = ShapeKind::Sphere;
  o.radius = r;
  o.p_WO = p;
  return o;
}
ObstacleSpec box(const Vec3& p, const Vec3& size, const Quat& q = Quat::Identity()) {
  ObstacleSpec o;
  o.shape = ShapeKind::Box;
  o.size = size;
  o.p_WO = p;
  o.q_WO = q;
  return o;
}
ObstacleSpec cylinder(const Vec3& p, double r, double h, const Quat& q = Quat::Identity()) {
  ObstacleSpec o;
  o.shape = ShapeKind::Cylinder;
  o.radius = r;
  o.height = h;
  o.p_WO = p;
  o.q_WO = q;
  return o;
}

WorldSpec room(const Vec3& size = Vec3(24, 18, 10)) {
  WorldSpec w;
  w.arena.size = size;
  return w;
}

void expect_clean(const ImageCheck& c, int min_hits) {
  EXPECT_EQ(c.wrong, 0) << c.first_wrong;
  EXPECT_GE(c.hits, min_hits);
  EXPECT_LE(c.excused, 1 + c.hits / 200) << "too many edge pixels excused";
}

// A Kinect-sized cast of w's spec state against test::ref_world (the near plane at the default
// near_m), every pixel; returns the image.
std::vector<float> expect_matches_reference(const WorldSpec& w, const Eigen::Isometry3d& T_WC) {
  const Intrinsics k = test::kinect_intrinsics();
  const auto z = test::cast_once(w, initial_state(w), T_WC, k);
  const double near = DepthCasterOptions{}.near_m;
  expect_clean(check_image(z, k, [&](const Vec3& d) { return test::ref_world(d, w, T_WC, near); }),
               k.width * k.height);
  return z;
}

TEST(CasterFloor, FlatFloorAt210SeenStraightDownReads210Everywhere) {
  // The paper's field: 2.4 x 1.8 m, the Kinect 2.10 m above its centre; at fx = 575.8 the view
  // is 2.33 x 1.75 m of floor, so every pixel sees the floor.
  const WorldSpec w = room(Vec3(2.4, 1.8, 3.0));
  const Intrinsics k = test::kinect_intrinsics();
  const auto z = test::cast_once(w, initial_state(w), test::looking_down(Vec3(1.2, 0.9, 2.1)), k);
  double worst = 0.0;
  for (float v : z) worst = std::max(worst, std::abs(v - 2.10));
  EXPECT_LT(worst, 1e-5);  // [m]; Z-depth, not ray length: the same at every pixel
}

TEST(CasterFloor, ObliqueViewOfTheRoomMatchesTheFacesItLeavesThrough) {
  const WorldSpec w = room();
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_at(Vec3(3, 2, 4), Vec3(20, 15, 1));
  const auto z = test::cast_once(w, initial_state(w), T_WC, k);
  const ImageCheck c =
      check_image(z, k, [&](const Vec3& d) { return test::ref_arena(d, T_WC, w.arena.size); });
  expect_clean(c, k.width * k.height);
}

TEST(CasterFloor, FromOutsideTheRoomItsNearFacesAreSeenFromBehindAndCulled) {
  // An eye above and beside a 4 x 3 x 2.5 m room: the ceiling and the near walls face away
  // (culled), the floor and the far walls' insides show, rays that miss the room read 0.
  const WorldSpec w = room(Vec3(4, 3, 2.5));
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_at(Vec3(-1.0, -0.5, 5.0), Vec3(2, 1.5, 0));
  const auto z = test::cast_once(w, initial_state(w), T_WC, k);
  const ImageCheck c =
      check_image(z, k, [&](const Vec3& d) { return test::ref_arena(d, T_WC, w.arena.size); });
  expect_clean(c, k.width * k.height / 10);
  EXPECT_LT(c.hits, k.width * k.height);  // some rays miss the room
}

// A sphere on the ray through pixel (400, 300), 1.5 m from the eye: that pixel reads the entry
// point, (1.5 - r) along the ray, and the whole image matches the reference.
TEST(CasterSphere, CentreDepthIsDistanceMinusRadiusAndSilhouetteIsExact) {
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 2.1));
  const Vec3 ray = ray_C(k, 400.5, 300.5);
  const double L = 1.5, r = 0.2;
  const Vec3 c_C = L * ray.normalized();
  WorldSpec w = room();
  w.obstacles.push_back(sphere(T_WC * c_C, r));
  const auto z = test::cast_once(w, initial_state(w), T_WC, k);
  EXPECT_NEAR(z[300 * 640 + 400], (L - r) / ray.norm(), 2e-7);  // Z of the point L - r away
  const ImageCheck c = check_image(z, k, [&](const Vec3& d) {
    return test::nearer(test::ref_sphere(d, c_C, r), test::ref_arena(d, T_WC, w.arena.size));
  });
  expect_clean(c, k.width * k.height);
}

TEST(CasterSphere, OnTheOpticalAxisReadsDistanceMinusRadius) {
  // An odd-sized image has a pixel centre on the axis.
  const Intrinsics k{500.0, 500.0, 160.5, 120.5, 321, 241};
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 3.0));
  WorldSpec w = room();
  w.obstacles.push_back(sphere(Vec3(12, 9, 1.0), 0.35));  // 2 m below the eye
  const auto z = test::cast_once(w, initial_state(w), T_WC, k);
  EXPECT_NEAR(z[120 * 321 + 160], 2.0 - 0.35, 1.2e-7);  // float rounding of 1.65
}

// The range (distance along the ray) to a sphere is least on the ray through its centre: a
// quadratic fitted to the ranges of the 5 x 5 pixels about the nearest pixel has its vertex
// where project() puts the centre.
TEST(CasterSphere, PointProjectsWithinFiveHundredthsOfAPixelOfProject) {
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 2.1));
  for (const Vec3& c_C : {Vec3(0.21, -0.13, 1.7), Vec3(-0.5, 0.33, 1.9), Vec3(0.013, 0.007, 1.2)}) {
    WorldSpec w = room();
    w.obstacles.push_back(sphere(T_WC * c_C, 0.25));
    const auto z = test::cast_once(w, initial_state(w), T_WC, k);
    const PixelPoint want = project(k, c_C);
    const int i0 = static_cast<int>(std::floor(want.u)), j0 = static_cast<int>(std::floor(want.v));
    Eigen::MatrixXd A(25, 6);
    Eigen::VectorXd b(25);
    int n = 0;
    for (int dj = -2; dj <= 2; ++dj) {
      for (int di = -2; di <= 2; ++di) {
        const PixelPoint p = pixel_centre(i0 + di, j0 + dj);
        const double Z = z[static_cast<std::size_t>(j0 + dj) * 640 + (i0 + di)];
        const double x = p.u - want.u, y = p.v - want.v;
        A.row(n) << 1.0, x, y, x * x, x * y, y * y;
        b(n++) = Z * ray_C(k, p.u, p.v).norm();  // the range
      }
    }
    const Eigen::VectorXd q = A.colPivHouseholderQr().solve(b);
    // Vertex of q0 + q1 x + q2 y + q3 x^2 + q4 x y + q5 y^2.
    Eigen::Matrix2d H;
    H << 2 * q(3), q(4), q(4), 2 * q(5);
    const Eigen::Vector2d vertex = H.inverse() * -Eigen::Vector2d(q(1), q(2));
    EXPECT_LT(vertex.norm(), 0.05)
        << "sphere at " << c_C.transpose() << ": vertex off by " << vertex.transpose() << " px";
    EXPECT_NEAR(q(0), c_C.norm() - 0.25, 1e-5);  // the least range is |c| - r
  }
}

TEST(CasterBox, AxisAlignedBoxTopReadsItsHeightAndMatchesEverywhere) {
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 2.1));
  WorldSpec w = room();
  w.obstacles.push_back(box(Vec3(12.2, 9.1, 0.08), Vec3(0.3, 0.2, 0.16)));  // 16 cm tall
  const auto z = test::cast_once(w, initial_state(w), T_WC, k);
  const PixelPoint top = project(k, T_WC.inverse() * Vec3(12.2, 9.1, 0.16));
  EXPECT_NEAR(z[static_cast<int>(top.v) * 640 + static_cast<int>(top.u)], 2.1 - 0.16, 2e-7);
  const Eigen::Isometry3d T_CB = T_WC.inverse() * pose(w.obstacles[0].p_WO);
  const ImageCheck c = check_image(z, k, [&](const Vec3& d) {
    return test::nearer(test::ref_box(d, T_CB, w.obstacles[0].size),
                        test::ref_arena(d, T_WC, w.arena.size));
  });
  expect_clean(c, k.width * k.height);
}

TEST(CasterBox, RotatedBoxesMatchTheReference) {
  const Eigen::Isometry3d T_WC = test::looking_at(Vec3(10, 6, 3), Vec3(13, 10, 0.5));
  const Quat qs[] = {Quat(Eigen::AngleAxisd(0.5, Vec3::UnitZ())),
                     Quat(Eigen::AngleAxisd(0.9, Vec3(1, 2, 3).normalized())),
                     Quat(Eigen::AngleAxisd(2.2, Vec3(-1, 0.3, 0.2).normalized()))};
  WorldSpec w = room();
  w.obstacles.push_back(box(Vec3(11.5, 8.5, 1.0), Vec3(0.6, 0.4, 1.0), qs[0]));
  w.obstacles.push_back(box(Vec3(12.5, 9.5, 1.4), Vec3(0.5, 0.8, 0.2), qs[1]));
  w.obstacles.push_back(box(Vec3(13.0, 8.2, 0.6), Vec3(0.3, 0.3, 0.9), qs[2]));
  expect_matches_reference(w, T_WC);
}

TEST(CasterCylinder, UprightAndTiltedCylindersMatchTheReference) {
  const Eigen::Isometry3d T_WC = test::looking_at(Vec3(10, 6, 3), Vec3(13, 10, 0.5));
  WorldSpec w = room();
  w.obstacles.push_back(cylinder(Vec3(11.6, 8.6, 0.75), 0.25, 1.5));
  w.obstacles.push_back(cylinder(Vec3(12.6, 9.4, 1.2), 0.3, 0.5,
                                 Quat(Eigen::AngleAxisd(1.1, Vec3(1, 1, 0).normalized()))));
  w.obstacles.push_back(
      cylinder(Vec3(12.0, 10.0, 0.3), 0.1, 1.2, Quat(Eigen::AngleAxisd(1.5707963, Vec3::UnitX()))));
  expect_matches_reference(w, T_WC);
}

TEST(CasterCylinder, ARayAlongTheAxisReadsTheCap) {
  // An odd-sized image has a pixel centre on the optical axis; straight above an upright
  // cylinder, that pixel's ray runs along the axis, never meeting the side.
  const Intrinsics k{500.0, 500.0, 160.5, 120.5, 321, 241};
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 3.0));
  WorldSpec w = room();
  w.obstacles.push_back(cylinder(Vec3(12, 9, 0.5), 0.2, 1.0));  // top 2 m below the eye
  const auto z = test::cast_once(w, initial_state(w), T_WC, k);
  EXPECT_EQ(z[120 * 321 + 160], 2.0f);
  const ImageCheck c =
      check_image(z, k, [&](const Vec3& d) { return test::ref_world(d, w, T_WC); });
  expect_clean(c, k.width * k.height);
}

// A box reaching from behind the camera to in front of it, a sphere and a cylinder straddling
// the camera's plane: clipped rectangles must lose no pixel.
TEST(CasterClipping, BodiesPartlyBehindTheCameraMatchTheReference) {
  const Eigen::Isometry3d T_WC = test::looking_at(Vec3(12, 9, 2), Vec3(12, 14, 1.5));
  WorldSpec w = room();
  // In C: x right, y down, z forward. Each body's centre is beside or behind the eye.
  const Vec3 p_box = T_WC * Vec3(0.5, 0.1, 0.3), p_sph = T_WC * Vec3(-0.6, -0.2, -0.1),
             p_cyl = T_WC * Vec3(0.1, 0.5, 0.2);
  const Quat q_WC(T_WC.linear());
  w.obstacles.push_back(box(p_box, Vec3(0.3, 0.4, 3.0), q_WC));  // long along z_C
  w.obstacles.push_back(sphere(p_sph, 0.7));
  w.obstacles.push_back(
      cylinder(p_cyl, 0.15, 2.0, q_WC * Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY()))));
  const auto z = expect_matches_reference(w, T_WC);
  // The box's near part covers the image's right side: it was drawn although its centre and
  // five of its corners are outside the view.
  EXPECT_LT(z[240 * 640 + 620], 1.0);
}

TEST(CasterClipping, ABodyAroundTheEyeIsNotSeenAndTheNearPlaneClips) {
  // The renderer culls back faces: from inside a sphere or box, the room shows. A box face
  // closer than near_m is clipped away and the room behind shows through it.
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 2.1));
  WorldSpec w = room();
  w.obstacles.push_back(sphere(Vec3(12, 9, 2.0), 0.5));
  w.obstacles.push_back(box(Vec3(12, 9, 2.2), Vec3(0.3, 0.3, 0.3)));
  auto z = test::cast_once(w, initial_state(w), T_WC, k);
  for (float v : z) ASSERT_FLOAT_EQ(v, 2.1f);
  WorldSpec w2 = room();
  w2.obstacles.push_back(box(Vec3(12, 9, 2.1 - 0.03 - 0.5), Vec3(2.0, 2.0, 1.0)));  // top 3 cm away
  z = test::cast_once(w2, initial_state(w2), T_WC, k);
  EXPECT_FLOAT_EQ(z[240 * 640 + 320], 2.1f);  // near_m = 0.05: the top face is clipped
  DepthCasterOptions o;
  o.near_m = 0.01;
  z = test::cast_once(w2, initial_state(w2), T_WC, k, o);
  EXPECT_NEAR(z[240 * 640 + 320], 0.03, 1e-7);
}

// Forty tumbling bodies of every kind below, beside and just in front of a Kinect 2.10 m above
// a 3 x 2.5 m floor, overlapping each other and the image's edges: every pixel of the image
// against the closed forms (this is where screen spans could lose a pixel).
TEST(CasterClutter, FortyTumblingBodiesMatchTheReference) {
  WorldSpec w = room(Vec3(3.0, 2.5, 2.5));
  w.meshes.push_back(test::cube_mesh(0.25));
  for (int i = 0; i < 40; ++i) {
    const Vec3 p(0.6 + 0.45 * (i % 5), 0.5 + 0.2 * (i / 5), 0.1 + 0.23 * (i % 9));
    const Quat q(Eigen::AngleAxisd(0.37 * i, Vec3(1.0, 0.3 * (i % 4), 0.5).normalized()));
    const double s = 0.06 + 0.03 * (i % 7);
    ObstacleSpec o;
    switch (i % 4) {
      case 0:
        o = sphere(p, s);
        break;
      case 1:
        o = box(p, Vec3(s, 2.0 * s, 0.7 * s), q);
        break;
      case 2:
        o = cylinder(p, 0.5 * s, 3.0 * s, q);
        break;
      default:
        o.shape = ShapeKind::Mesh;
        o.mesh = 0;
        o.p_WO = p;
        o.q_WO = q;
    }
    w.obstacles.push_back(o);
  }
  const auto z = expect_matches_reference(w, test::looking_down(Vec3(1.5, 1.25, 2.1)));
  int near = 0;  // pixels nearer than the floor: the bodies fill much of the image
  for (float v : z) near += v < 2.09f;
  EXPECT_GT(near, 640 * 480 / 4);
}

// The small world's two vehicle models (the quadrotor mesh, and a disc of r = 0.25 m, 8 cm high)
// in a big room, one drone of each under the camera.
WorldSpec drone_world() {
  WorldSpec w = render::test::small_world();
  w.arena.size = Vec3(24, 18, 10);
  w.obstacles.clear();
  w.drones.clear();
  for (int m = 0; m < 2; ++m) {
    DroneSpec d;
    d.model = m;
    d.community = m;
    d.start_W = Vec3(11.7 + 0.6 * m, 9.0, 1.0);
    w.drones.push_back(d);
  }
  return w;
}

TEST(CasterDrones, MeshDroneAndDiscDroneAtTheirStatePoses) {
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 2.1));
  const WorldSpec w = drone_world();
  SimState s = initial_state(w);
  s.drones[0].p_WB = Vec3(11.8, 9.1, 1.2);
  s.drones[0].q_WB = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 0.5, 0).normalized()));
  s.drones[1].q_WB = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
  const auto z = test::cast_once(w, s, T_WC, k);
  const ImageCheck c = check_image(z, k, [&](const Vec3& d) {
    RefHit h = test::ref_arena(d, T_WC, w.arena.size);
    h = test::nearer(h, test::ref_mesh(d, T_WC.inverse() * pose(s.drones[0].p_WB, s.drones[0].q_WB),
                                       w.meshes[0]));
    h = test::nearer(
        h, test::ref_cylinder(d, T_WC.inverse() * pose(s.drones[1].p_WB, s.drones[1].q_WB), 0.25,
                              0.08));
    return h;
  });
  expect_clean(c, k.width * k.height);
  // Both are there: each covers many pixels nearer than the floor.
  int near_floor = 0;
  for (float v : z) near_floor += v < 1.5f;
  EXPECT_GT(near_floor, 5000);
}

TEST(CasterDrones, StateWithoutDronesDrawsThemAtTheirStartLevel) {
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 2.1));
  const WorldSpec w = drone_world();
  SimState level = initial_state(w);
  const auto with_state = test::cast_once(w, level, T_WC, k);
  const auto without = test::cast_once(w, SimState{}, T_WC, k);
  EXPECT_EQ(with_state, without);
}

TEST(CasterMeshes, CubeMeshObstacleMatchesTheBoxItTriangulates) {
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_at(Vec3(10, 6, 3), Vec3(13, 10, 0.5));
  WorldSpec w = room();
  w.meshes.push_back(test::cube_mesh(0.7));
  ObstacleSpec m;
  m.shape = ShapeKind::Mesh;
  m.mesh = 0;
  m.p_WO = Vec3(12.0, 9.0, 1.0);
  m.q_WO = Quat(Eigen::AngleAxisd(0.8, Vec3(0.2, 1, 0.4).normalized()));
  w.obstacles.push_back(m);
  const auto z = test::cast_once(w, initial_state(w), T_WC, k);
  const Eigen::Isometry3d T_CB = T_WC.inverse() * pose(m.p_WO, m.q_WO);
  const ImageCheck c = check_image(z, k, [&](const Vec3& d) {
    return test::nearer(test::ref_box(d, T_CB, Vec3::Constant(0.7)),
                        test::ref_arena(d, T_WC, w.arena.size));
  });
  expect_clean(c, k.width * k.height);
}

TEST(CasterMeshes, MeshObstacleWithoutItsMeshIsTheBoxOfItsSize) {
  const Intrinsics k = test::kinect_intrinsics();
  const Eigen::Isometry3d T_WC = test::looking_down(Vec3(12, 9, 2.1));
  WorldSpec w = room();
  ObstacleSpec m;
  m.shape = ShapeKind::Mesh;
  m.mesh = 3;  // no such mesh: the renderer draws the box of `size`
  m.size = Vec3(0.4, 0.3, 0.2);
  m.p_WO = Vec3(12.0, 9.0, 1.0);
  w.obstacles.push_back(m);
  WorldSpec b = room();
  b.obstacles.push_back(box(m.p_WO, m.size));
  EXPECT_EQ(test::cast_once(w, initial_state(w), T_WC, k),
            test::cast_once(b, initial_state(b), T_WC, k));
}

}  // namespace
}  // namespace cmasim::perception
