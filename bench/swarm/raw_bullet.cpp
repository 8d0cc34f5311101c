// swarm_raw_bullet N M [S]: steps the swarm-arena-v1 bodies with plain Bullet and the same
// settings as the engine (elastic contacts, box walls, no sleeping, CCD thresholds), applying a
// fixed hover force to every drone. Prints steps per second and the real-time factor.
#include <btBulletDynamicsCommon.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "swarm_scene.hpp"

using namespace cmasim;

namespace {

btVector3 bt(const Vec3& v) {
  return btVector3(v.x(), v.y(), v.z());
}

struct RawWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<btRigidBody*> drones;

  btRigidBody* add(btCollisionShape* shape, double mass, const btVector3& inertia, const Vec3& p,
                   bool gravity, double restitution, double friction) {
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape, inertia);
    ci.m_startWorldTransform.setIdentity();
    ci.m_startWorldTransform.setOrigin(bt(p));
    ci.m_restitution = restitution;
    ci.m_friction = friction;
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(DISABLE_DEACTIVATION);
    if (mass > 0) {
      if (!gravity) body->setFlags(body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
      btVector3 lo, hi;
      shape->getAabb(btTransform::getIdentity(), lo, hi);
      const btVector3 e = hi - lo;
      body->setCcdMotionThreshold(0.5 * e[e.minAxis()]);
      body->setCcdSweptSphereRadius(0.25 * e[e.minAxis()]);
    }
    world.addRigidBody(body.get());
    if (mass > 0 && !gravity) body->setGravity(btVector3(0, 0, 0));
    bodies.push_back(std::move(body));
    return bodies.back().get();
  }
  ~RawWorld() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
};

}  // namespace

int main(int argc, char** argv) {
  int n = 0, m = 0;
  double duration = 10.0;
  bench::parse_size(argc, argv, n, m, duration);
  const auto spec = bench::load_swarm_arena(n, m, duration);

  gContactBreakingThreshold = 1e-7;  // as the engine (engine/src/physics/bullet_world.cpp)
  RawWorld w;
  w.world.setGravity(bt(spec->physics.gravity_W));
  btContactSolverInfo& info = w.world.getSolverInfo();
  info.m_splitImpulse = 1;
  info.m_splitImpulsePenetrationThreshold = 1.0;
  info.m_restitutionVelocityThreshold = 0.0;

  const Vec3 size = spec->arena.size;
  const double t = std::max(1.0, 0.1 * size.maxCoeff());
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      Vec3 half = 0.5 * size + Vec3::Constant(t);
      half[axis] = 0.5 * t;
      Vec3 centre = 0.5 * size;
      centre[axis] = side == 0 ? -0.5 * t : size[axis] + 0.5 * t;
      auto* box = new btBoxShape(bt(half));
      box->setMargin(0.001);
      w.shapes.emplace_back(box);
      w.add(box, 0, btVector3(0, 0, 0), centre, false, 1.0, 0.0);
    }
  const VehicleModel& model = spec->models.empty() ? VehicleModel{} : spec->models[0];
  btCollisionShape* drone_shape = nullptr;
  if (!spec->drones.empty()) {
    // The model's own collision shape, as the engine builds it.
    switch (model.collision) {
      case CollisionKind::Sphere:
        drone_shape = new btSphereShape(model.collision_radius);
        break;
      case CollisionKind::Box:
        drone_shape = new btBoxShape(bt(0.5 * model.collision_size));
        drone_shape->setMargin(0.001);
        break;
      case CollisionKind::Cylinder:
        drone_shape = new btCylinderShapeZ(btVector3(model.collision_radius, model.collision_radius,
                                                     0.5 * model.collision_height));
        drone_shape->setMargin(0.001);
        break;
    }
    w.shapes.emplace_back(drone_shape);
  }
  for (const DroneSpec& d : spec->drones)
    w.drones.push_back(
        w.add(drone_shape, model.mass, bt(model.inertia_B), d.start_W, true, 0.5, 0.5));
  for (const ObstacleSpec& o : spec->obstacles) {
    auto* sphere = new btSphereShape(o.radius);
    w.shapes.emplace_back(sphere);
    btVector3 inertia;
    sphere->calculateLocalInertia(o.mass, inertia);
    btRigidBody* b = w.add(sphere, o.mass, inertia, o.p_WO, o.gravity, o.restitution, o.friction);
    b->setLinearVelocity(bt(o.v_WO_W));
  }

  const double h = 1.0 / spec->physics.rate_hz;
  const long steps = static_cast<long>(duration * spec->physics.rate_hz + 0.5);
  const btVector3 hover(0, 0, model.mass * 9.81);
  const auto start = std::chrono::steady_clock::now();
  for (long s = 0; s < steps; ++s) {
    for (btRigidBody* d : w.drones) d->applyCentralForce(hover);
    w.world.stepSimulation(h, 1, h);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("raw-bullet %dx%d: %ld steps in %.3f s: %.0f steps/s, %.2fx real time\n", n, m, steps,
              wall, steps / wall, duration / wall);
  return 0;
}
