#include "physics/bullet_world.hpp"

#include <btBulletDynamicsCommon.h>

#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "physics/elastic_impacts.hpp"

namespace cmasim {
namespace {

btVector3 bt(const Vec3& v) {
  return btVector3(v.x(), v.y(), v.z());
}
Vec3 eig(const btVector3& v) {
  return Vec3(v.x(), v.y(), v.z());
}
// Eigen stores (x, y, z, w) but constructs from (w, x, y, z); Bullet constructs from (x, y, z, w).
btQuaternion bt(const Quat& q) {
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
Eigen::Matrix3d eig(const btMatrix3x3& B) {
  Eigen::Matrix3d R;
  R << B[0][0], B[0][1], B[0][2], B[1][0], B[1][1], B[1][2], B[2][0], B[2][1], B[2][2];
  return R;
}
// The orientation of a transform. Eigen's conversion is the same arithmetic as Bullet's
// btMatrix3x3::getRotation (same branches, same operation order: bit-identical results), at a
// fraction of the instructions of Bullet's inlined version.
Quat rotation_of(const btTransform& T) {
  return Quat(eig(T.getBasis()));
}

// Collision margin of convex shapes. Bullet's 4 cm default is added outside hulls and would
// make a drone hover above the floor; 1 mm is below anything the tests resolve.
constexpr double kMargin = 0.001;

// See the constructor.
constexpr double kContactBreakingFraction = 1e-7;

// A contact point at most this far apart [m] counts as touching (docs/output.md, events.csv):
// far above rounding, far below anything the tests resolve.
constexpr double kTouchingDistance = 1e-6;

}  // namespace

void check_bullet_precision() {
  // Link-time guard: odr-use a non-virtual member whose signature contains btScalar. Against a
  // library of the other precision this is an undefined reference, not a silent mismatch.
  static void (btRigidBody::*const set_damping)(btScalar, btScalar) = &btRigidBody::setDamping;
  (void)set_damping;
  static_assert(sizeof(btScalar) == sizeof(double), "cmasim is built for Bullet's float64 build");

  // Run-time guard: a mismatched build returns garbage (often zero) inertia.
  btSphereShape sphere(0.5);
  btVector3 inertia(0, 0, 0);
  sphere.calculateLocalInertia(2.0, inertia);
  const double expected = 0.4 * 2.0 * 0.25;
  if (std::abs(inertia.x() - expected) > 1e-9 * expected)
    throw std::runtime_error(
        "Bullet library does not match its headers' precision (sphere "
        "inertia " +
        std::to_string(inertia.x()) + ", expected 0.2)");
}

// Bullet's contact-manifold and collision-algorithm pools, sized to the world: one entry for
// each pair of bodies whose bounding boxes overlap. Bullet's default of 4096 each is written
// through at construction (megabytes of fresh pages), which was an eighth of a short run's
// time. Measured peaks: at most 1.5 pairs per body (977 pairs among 645 bodies in a stress
// campaign's trial; 623 in the 1000-drone swarm of 2006 bodies; 51 in
// worlds/stress/adversarial_box.yaml), so 4 per body leaves a wide margin. Beyond the pool,
// Bullet allocates from the heap: the same physics, only slower.
namespace {
btDefaultCollisionConstructionInfo pool_sizes(const WorldSpec& spec) {
  constexpr int kPairsPerBody = 4, kArenaWalls = 6, kSmallest = 256, kLargest = 4096;
  const std::size_t bodies = spec.drones.size() + spec.obstacles.size() + kArenaWalls;
  const int n = static_cast<int>(std::min<std::size_t>(
      kLargest, std::max<std::size_t>(kSmallest, kPairsPerBody * bodies + 64)));
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = n;
  info.m_defaultMaxCollisionAlgorithmPoolSize = n;
  return info;
}
}  // namespace

BulletWorld::BulletWorld(const WorldSpec& spec, bool track_static_impulse)
    : spec_(spec), track_static_impulse_(track_static_impulse) {
  check_bullet_precision();
  // Contact breaking threshold, as a fraction of each shape's size. Bullet's 2 % keeps
  // speculative contacts that shave restitution off every impact. Exactly 0 is worse: a
  // manifold drops every point whose two ends differ tangentially by more than the threshold,
  // and rounding alone makes a fresh point's ends differ, so contacts flickered in and out and
  // a drone lying on the floor sank into it and slid through a wall. 1e-7 of the size is far
  // above rounding and far below anything speculative. A process-wide global, set before any
  // contact exists (written only once, so worlds built on several threads merely read it).
  if (gContactBreakingThreshold != kContactBreakingFraction)
    gContactBreakingThreshold = kContactBreakingFraction;

  config_ = std::make_unique<btDefaultCollisionConfiguration>(pool_sizes(spec));
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  // A moving obstacle touches a handful of others at most; walls and static bodies count too.
  const int n_drones = static_cast<int>(spec.drones.size());
  world_ = std::make_unique<ImpactDynamicsWorld>(
      dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get(),
      BodyId::obstacle(0, n_drones), 4 * static_cast<int>(spec.obstacles.size()) + 16);
  world_->setGravity(bt(spec.physics.gravity_W));

  // Elastic contacts: split impulse so penetration recovery adds no energy, and no velocity
  // threshold below which restitution is dropped (slow bodies would stick).
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_splitImpulse = 1;
  info.m_splitImpulsePenetrationThreshold = 1.0;
  info.m_restitutionVelocityThreshold = 0.0;

  // Arena: six static boxes around [0, size] (infinite planes would overlap every body in the
  // broadphase). Thick enough that nothing crosses a wall in one step.
  const Vec3 size = spec.arena.size;
  const double t = std::max(1.0, 0.1 * size.maxCoeff());
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Vec3 half = 0.5 * size + Vec3::Constant(t);
      half[axis] = 0.5 * t;
      Vec3 centre = 0.5 * size;
      centre[axis] = side == 0 ? -0.5 * t : size[axis] + 0.5 * t;
      auto* box = new btBoxShape(bt(half));
      box->setMargin(kMargin);
      shapes_.emplace_back(box);
      add_body(box, 0.0, Vec3::Zero(), centre, Quat::Identity(), BodyId::kArena, false,
               spec.arena.restitution, spec.arena.friction);
    }
  }

  drone_force_W_.assign(spec.drones.size(), Vec3::Zero());
  drone_torque_W_.assign(spec.drones.size(), Vec3::Zero());
  // Drones, in spec order. Each model's shape is shared by its drones.
  std::vector<btCollisionShape*> model_shapes(spec.models.size(), nullptr);
  drones_.reserve(spec.drones.size());
  for (std::size_t i = 0; i < spec.drones.size(); ++i) {
    const DroneSpec& d = spec.drones[i];
    const VehicleModel& m = spec.models[d.model];
    if (!model_shapes[d.model]) model_shapes[d.model] = make_drone_shape(m);
    btRigidBody* body =
        add_body(model_shapes[d.model], m.mass, m.inertia_B, d.start_W, Quat::Identity(),
                 BodyId::drone(static_cast<int>(i)), true, m.restitution, m.friction);
    drones_.push_back(body);
  }

  // Obstacles, in spec order (creation order is part of determinism).
  obstacles_.reserve(spec.obstacles.size());
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
    const ObstacleSpec& o = spec.obstacles[i];
    const bool is_static = o.mass == 0.0;
    btCollisionShape* shape = make_obstacle_shape(o, is_static);
    btVector3 inertia(0, 0, 0);
    if (!is_static) shape->calculateLocalInertia(o.mass, inertia);
    btRigidBody* body = add_body(shape, o.mass, eig(inertia), o.p_WO, o.q_WO,
                                 BodyId::obstacle(static_cast<int>(i), n_drones), o.gravity,
                                 o.restitution, o.friction);
    if (!is_static) {
      body->setLinearVelocity(bt(o.v_WO_W));
      body->setAngularVelocity(bt(o.w_WO_W));
      btVector3 lo, hi;
      shape->getAabb(btTransform::getIdentity(), lo, hi);
      const btVector3 extent = hi - lo;
      const double quarter_half_extent = 0.25 * 0.5 * extent[extent.minAxis()];
      moving_.emplace_back(body, 1.0 / (quarter_half_extent * quarter_half_extent));
      const Vec3 I = eig(inertia);
      if (I.maxCoeff() - I.minCoeff() > 1e-12 * I.maxCoeff()) {
        // No gyroscopic term in Bullet's step: step() integrates the rotation itself.
        body->setFlags(body->getFlags() & ~(BT_ENABLE_GYROSCOPIC_FORCE_EXPLICIT |
                                            BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_WORLD |
                                            BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY));
        tumblers_.push_back({body, I, o.q_WO});
      }
    }
    obstacles_.push_back(body);
  }
}

BulletWorld::~BulletWorld() {
  for (auto& body : bodies_) world_->removeRigidBody(body.get());
}

btRigidBody* BulletWorld::add_body(btCollisionShape* shape, double mass, const Vec3& inertia,
                                   const Vec3& p_W, const Quat& q_W, int user_index, bool gravity,
                                   double restitution, double friction) {
  btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape, bt(inertia));
  ci.m_startWorldTransform = btTransform(bt(q_W), bt(p_W));
  ci.m_restitution = restitution;
  ci.m_friction = friction;
  ci.m_rollingFriction = 0.0;
  ci.m_spinningFriction = 0.0;
  ci.m_linearDamping = 0.0;
  ci.m_angularDamping = 0.0;
  auto body = std::make_unique<btRigidBody>(ci);
  body->setUserIndex(user_index);
  // Sleeping bodies ignore applied forces (a hovering drone would freeze after 2 s).
  body->setActivationState(DISABLE_DEACTIVATION);
  if (mass > 0.0) {
    if (!gravity) body->setFlags(body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    // Continuous collision detection only as a safety net: it engages when a body moves more
    // than half its smallest half-size in one step (fast CCD impacts are not exactly elastic).
    btVector3 lo, hi;
    shape->getAabb(btTransform::getIdentity(), lo, hi);
    const btVector3 extent = hi - lo;
    const double half_min = 0.5 * extent[extent.minAxis()];
    body->setCcdMotionThreshold(half_min);
    body->setCcdSweptSphereRadius(0.5 * half_min);
  }
  world_->addRigidBody(body.get());
  if (mass > 0.0 && !gravity) body->setGravity(btVector3(0, 0, 0));
  btRigidBody* raw = body.get();
  bodies_.push_back(std::move(body));
  return raw;
}

btCollisionShape* BulletWorld::make_obstacle_shape(const ObstacleSpec& o, bool is_static) {
  btCollisionShape* shape = nullptr;
  switch (o.shape) {
    case ShapeKind::Sphere:
      shape = new btSphereShape(o.radius);  // a sphere's margin is its radius: nothing to add
      break;
    case ShapeKind::Box:
      shape = new btBoxShape(bt(0.5 * o.size));
      shape->setMargin(kMargin);
      break;
    case ShapeKind::Cylinder:
      shape = new btCylinderShapeZ(btVector3(o.radius, o.radius, 0.5 * o.height));
      shape->setMargin(kMargin);
      break;
    case ShapeKind::Mesh: {
      const MeshData& mesh = spec_.meshes[o.mesh];
      if (is_static) {
        // Exact triangles for static meshes (BVH shapes cannot move).
        auto array = std::make_unique<btTriangleIndexVertexArray>();
        btIndexedMesh part;
        part.m_numTriangles = static_cast<int>(mesh.triangles.size());
        part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(mesh.triangles.data());
        part.m_triangleIndexStride = sizeof(mesh.triangles[0]);
        part.m_numVertices = static_cast<int>(mesh.vertices.size());
        part.m_vertexBase = reinterpret_cast<const unsigned char*>(mesh.vertices.data());
        part.m_vertexStride = sizeof(mesh.vertices[0]);
        part.m_indexType = PHY_INTEGER;
        part.m_vertexType = PHY_DOUBLE;
        array->addIndexedMesh(part, PHY_INTEGER);
        shape = new btBvhTriangleMeshShape(array.get(), true);
        mesh_arrays_.push_back(std::move(array));
      } else {
        // Moving meshes collide as their convex hull; the mesh origin is the centre of mass.
        auto* hull = new btConvexHullShape();
        for (const Vec3& v : mesh.vertices) hull->addPoint(bt(v), false);
        hull->recalcLocalAabb();
        hull->optimizeConvexHull();
        hull->setMargin(kMargin);
        shape = hull;
      }
      break;
    }
  }
  shapes_.emplace_back(shape);
  return shape;
}

btCollisionShape* BulletWorld::make_drone_shape(const VehicleModel& m) {
  btCollisionShape* shape = nullptr;
  switch (m.collision) {
    case CollisionKind::Cylinder:
      shape = new btCylinderShapeZ(
          btVector3(m.collision_radius, m.collision_radius, 0.5 * m.collision_height));
      shape->setMargin(kMargin);
      break;
    case CollisionKind::Sphere:
      shape = new btSphereShape(m.collision_radius);
      break;
    case CollisionKind::Box:
      shape = new btBoxShape(bt(0.5 * m.collision_size));
      shape->setMargin(kMargin);
      break;
  }
  shapes_.emplace_back(shape);
  return shape;
}

void BulletWorld::read_drone(int i, DroneState& s, Eigen::Matrix3d& R_WB) const {
  const btRigidBody* b = drones_[i];
  const btTransform& T = b->getCenterOfMassTransform();
  R_WB = eig(T.getBasis());
  s.p_WB = eig(T.getOrigin());
  s.q_WB = Quat(R_WB);
  s.v_WB_W = eig(b->getLinearVelocity());
  s.w_WB_B = R_WB.transpose() * eig(b->getAngularVelocity());
}

void BulletWorld::read_obstacle(int i, ObstacleState& s) const {
  const btRigidBody* b = obstacles_[i];
  const btTransform& T = b->getCenterOfMassTransform();
  s.p_WO = eig(T.getOrigin());
  s.q_WO = rotation_of(T);
  s.v_WO_W = eig(b->getLinearVelocity());
  s.w_WO_W = eig(b->getAngularVelocity());
}

void BulletWorld::apply_drone_wrench(int i, const Vec3& f_W, const Vec3& tau_W) {
  drone_force_W_[i] += f_W;
  drone_torque_W_[i] += tau_W;
}

namespace {

// Rotation of the body frame about its principal axis k by angle a: R <- R Rot_k(a), while the
// body-frame angular momentum turns the other way (the world-frame momentum is unchanged).
void rotate_about_body_axis(int k, double a, Quat& q_WB, Vec3& pi_B) {
  const Eigen::AngleAxisd rot(a, Vec3::Unit(k));
  q_WB = q_WB * Quat(rot);
  pi_B = rot.inverse() * pi_B;
}

// Torque-free rotation over h by the symplectic splitting of Dullweber, Leimkuhler and
// McLachlan (J. Chem. Phys. 107, 1997): exact rotations about the principal axes in the order
// 1, 2, 3, 2, 1 with half, half, full, half, half steps. It keeps the angular momentum exactly
// and the energy within a bounded O(h^2) error, without drift (Bullet's implicit gyroscopic
// step damps a tumbling box's energy by ~30% in 20 s).
void free_rotation(const Vec3& I, double h, Quat& q_WB, Vec3& pi_B) {
  rotate_about_body_axis(0, 0.5 * h * pi_B.x() / I.x(), q_WB, pi_B);
  rotate_about_body_axis(1, 0.5 * h * pi_B.y() / I.y(), q_WB, pi_B);
  rotate_about_body_axis(2, h * pi_B.z() / I.z(), q_WB, pi_B);
  rotate_about_body_axis(1, 0.5 * h * pi_B.y() / I.y(), q_WB, pi_B);
  rotate_about_body_axis(0, 0.5 * h * pi_B.x() / I.x(), q_WB, pi_B);
  q_WB.normalize();
}

}  // namespace

void BulletWorld::step(double h) {
  // Substeps: enough that no moving obstacle travels more than a quarter of its smallest
  // half-extent per substep. Drones do not count: their contacts are inelastic anyway and CCD
  // keeps them from tunnelling, while a knocked or falling drone would substep the whole world.
  // The count is chosen again before every substep for what is left of the step: an impact
  // inside the step can speed a light body up several times (a 0.2 kg ball struck by a 40 kg
  // box), and Bullet's continuous collision response would then stop it dead.
  static_impulse_W_ = Vec3::Zero();
  double remaining = h;
  int taken = 0;
  for (;;) {
    // ratio = max |v| remaining / (size / 4), from squared speeds: one square root per step.
    double ratio2 = 0.0;
    for (const auto& [body, inv_quarter2] : moving_)
      ratio2 = std::max(ratio2, body->getLinearVelocity().length2() * inv_quarter2);
    const double ratio = std::sqrt(ratio2) * remaining;
    const int n = std::clamp(static_cast<int>(std::ceil(ratio)), 1, kMaxSubsteps - taken);
    const double dt = n == 1 ? remaining : remaining / n;
    for (std::size_t i = 0; i < drones_.size(); ++i) {
      drones_[i]->applyCentralForce(bt(drone_force_W_[i]));
      drones_[i]->applyTorque(bt(drone_torque_W_[i]));
    }
    substep(dt);
    ++taken;
    if (n == 1) break;
    remaining -= dt;
  }
  last_substeps_ = taken;
  std::fill(drone_force_W_.begin(), drone_force_W_.end(), Vec3::Zero());
  std::fill(drone_torque_W_.begin(), drone_torque_W_.end(), Vec3::Zero());
}

void BulletWorld::substep(double h) {
  for (Tumbler& t : tumblers_) t.q_before = rotation_of(t.body->getCenterOfMassTransform());
  // Exactly one internal step of h: the defaults would step at 60 Hz and interpolate.
  world_->stepSimulation(h, 1, h);
  if (track_static_impulse_)
    static_impulse_W_ += static_impulse_of_last_substep() + world_->last_static_impulse();
  // Bullet moved each tumbler's orientation with its post-contact angular velocity held fixed
  // in the world; redo that rotation from the pre-step orientation with the exact torque-free
  // flow. Contact impulses were applied at the pre-step orientation, as Bullet does.
  for (Tumbler& t : tumblers_) {
    btRigidBody* b = t.body;
    Quat q = t.q_before;
    Vec3 pi_B = t.inertia_B.cwiseProduct(q.conjugate() * eig(b->getAngularVelocity()));
    free_rotation(t.inertia_B, h, q, pi_B);
    btTransform T = b->getCenterOfMassTransform();
    T.setRotation(bt(q));
    b->setCenterOfMassTransform(T);
    b->setAngularVelocity(bt(q * pi_B.cwiseQuotient(t.inertia_B)));
    b->updateInertiaTensor();
  }
}

void BulletWorld::touching_pairs(std::vector<std::uint64_t>& keys) const {
  keys.clear();
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    bool touching = false;
    for (int c = 0; c < manifold->getNumContacts() && !touching; ++c)
      touching = manifold->getContactPoint(c).getDistance() <= kTouchingDistance;
    if (!touching) continue;
    auto a = static_cast<std::uint64_t>(manifold->getBody0()->getUserIndex());
    auto b = static_cast<std::uint64_t>(manifold->getBody1()->getUserIndex());
    if (a > b) std::swap(a, b);
    keys.push_back(a << 32 | b);
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

void BulletWorld::deepest_penetrations(std::span<BodyPenetration> out) const {
  for (BodyPenetration& p : out) p = BodyPenetration{};
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    double depth = 0.0;
    for (int c = 0; c < manifold->getNumContacts(); ++c)
      depth = std::max(depth, -manifold->getContactPoint(c).getDistance());
    if (depth <= 0.0) continue;
    // User index 0 is the arena; bodies are numbered from 1 (drones, then obstacles).
    const int a = manifold->getBody0()->getUserIndex() - 1;
    const int b = manifold->getBody1()->getUserIndex() - 1;
    if (a >= 0 && depth > out[a].depth) out[a] = BodyPenetration{depth, b};
    if (b >= 0 && depth > out[b].depth) out[b] = BodyPenetration{depth, a};
  }
}

Vec3 BulletWorld::static_impulse_of_last_substep() const {
  // The solver pushes body 0 along +normalWorldOnB (and body 1 along -n) by each point's
  // applied impulse, and likewise along the two friction directions. Predictive (CCD) contacts
  // live in the dispatcher's manifolds too until the next step.
  const int first_obstacle = 1 + drone_count();
  Vec3 sum = Vec3::Zero();
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    const auto* b0 = static_cast<const btRigidBody*>(manifold->getBody0());
    const auto* b1 = static_cast<const btRigidBody*>(manifold->getBody1());
    const bool s0 = b0->getInvMass() == 0.0, s1 = b1->getInvMass() == 0.0;
    if (s0 == s1) continue;  // both moving (momentum stays inside) or both static
    const btRigidBody* moving = s0 ? b1 : b0;
    if (moving->getUserIndex() < first_obstacle) continue;  // a drone
    const double sign = s0 ? -1.0 : 1.0;                    // the moving body is body 1 or 0
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& pt = manifold->getContactPoint(c);
      const btVector3 j = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                          pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                          pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
      sum += sign * eig(j);
    }
  }
  return sum;
}

double BulletWorld::obstacle_kinetic_energy() const {
  double e = 0.0;
  for (const btRigidBody* b : obstacles_) {
    if (b->getInvMass() == 0.0) continue;
    const btVector3 v = b->getLinearVelocity();
    const btVector3 w = b->getAngularVelocity();
    // Rotational energy 1/2 w^T I w, in the body's principal axes.
    btVector3 Iw(0, 0, 0);
    const btMatrix3x3& R = b->getCenterOfMassTransform().getBasis();
    const btVector3 inv_local = b->getInvInertiaDiagLocal();
    const btVector3 w_local = w * R;  // R^T w
    for (int k = 0; k < 3; ++k) Iw[k] = inv_local[k] > 0 ? w_local[k] / inv_local[k] : 0.0;
    e += 0.5 * v.length2() / b->getInvMass() + 0.5 * w_local.dot(Iw);
  }
  return e;
}

Vec3 BulletWorld::obstacle_momentum() const {
  Vec3 p = Vec3::Zero();
  for (const btRigidBody* b : obstacles_)
    if (b->getInvMass() > 0.0) p += eig(b->getLinearVelocity()) / b->getInvMass();
  return p;
}

double BulletWorld::obstacle_mass(int i) const {
  const double inv = obstacles_[i]->getInvMass();
  return inv > 0.0 ? 1.0 / inv : 0.0;
}

bool BulletWorld::any_body_asleep() const {
  for (const auto& b : bodies_)
    if (b->getActivationState() == ISLAND_SLEEPING) return true;
  return false;
}

}  // namespace cmasim
