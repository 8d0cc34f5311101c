#include "physics/elastic_impacts.hpp"

#include <cmath>

namespace cmasim {
namespace {

// Contact points whose normals lie within ~8 degrees of the deepest one's share its impulse.
constexpr double kSameNormal = 0.99;

// The velocity a body will have at the start of the solve: Bullet's solver adds the step's
// external force impulse before it looks at contacts.
btVector3 solver_velocity(const btRigidBody& b, double dt) {
  return b.getLinearVelocity() + b.getTotalForce() * (b.getInvMass() * dt);
}
btVector3 solver_angular_velocity(const btRigidBody& b, double dt) {
  return b.getAngularVelocity() + b.getInvInertiaTensorWorld() * b.getTotalTorque() * dt;
}

// Inverse effective mass of a body at offset r along n: 1/m + n . ((I^-1 (r x n)) x r).
double inverse_mass_along(const btRigidBody& b, const btVector3& r, const btVector3& n) {
  if (b.getInvMass() == 0.0) return 0.0;
  const btVector3 rxn = r.cross(n);
  return b.getInvMass() + n.dot((b.getInvInertiaTensorWorld() * rxn).cross(r));
}

}  // namespace

double ElasticImpacts::approach_speed(const Contact& c) const {
  const btVector3 v_a =
      solver_velocity(*c.a, dt_) + solver_angular_velocity(*c.a, dt_).cross(c.r_a);
  const btVector3 v_b =
      solver_velocity(*c.b, dt_) + solver_angular_velocity(*c.b, dt_).cross(c.r_b);
  return c.n.dot(v_a - v_b);
}

Vec3 ElasticImpacts::resolve(btDispatcher& dispatcher, double dt) {
  dt_ = dt;
  contacts_.clear();
  // Collect: one contact per manifold between two non-drone bodies, at least one moving.
  const int n_manifolds = dispatcher.getNumManifolds();
  for (int m = 0; m < n_manifolds; ++m) {
    btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    auto* a = const_cast<btRigidBody*>(btRigidBody::upcast(manifold->getBody0()));
    auto* b = const_cast<btRigidBody*>(btRigidBody::upcast(manifold->getBody1()));
    if (!a || !b) continue;
    if (is_drone(*a) || is_drone(*b)) continue;
    if (a->getInvMass() == 0.0 && b->getInvMass() == 0.0) continue;

    // The deepest penetrating point gives the normal: for a sphere on the edge of a triangle
    // mesh it is the one whose triangle faces the sphere (its neighbours report the edge). The
    // impulse acts at the centroid of the points sharing that normal: the middle of a box's
    // face lying flat on a wall, so it bounces back without spin. Separating pairs are kept too:
    // an impulse on another pair can turn them around.
    int deepest = -1;
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const double d = manifold->getContactPoint(k).getDistance();
      if (d <= 0.0 && (deepest < 0 || d < manifold->getContactPoint(deepest).getDistance()))
        deepest = k;
    }
    if (deepest < 0) continue;  // only predictive (CCD) points: not touching yet
    const btManifoldPoint& ref = manifold->getContactPoint(deepest);
    const btVector3 n = ref.m_normalWorldOnB;
    btVector3 p_sum(0, 0, 0);
    int used = 0;
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& pt = manifold->getContactPoint(k);
      if (pt.getDistance() > 0.0 || pt.m_normalWorldOnB.dot(n) < kSameNormal) continue;
      p_sum += 0.5 * (pt.getPositionWorldOnA() + pt.getPositionWorldOnB());
      ++used;
    }
    const btVector3 p = p_sum / static_cast<double>(used);
    const btVector3 x_a = a->getCenterOfMassPosition(), x_b = b->getCenterOfMassPosition();
    Contact c{a, b, p - x_a, p - x_b, n, ref.m_combinedRestitution, 0.0};
    const double w = inverse_mass_along(*a, c.r_a, c.n) + inverse_mass_along(*b, c.r_b, c.n);
    if (!(w > 0.0)) continue;
    c.k_inv = 1.0 / w;
    contacts_.push_back(c);
  }

  // Resolve: Gauss-Seidel over the pairs, each impulse from the current velocities.
  Vec3 static_impulse_W = Vec3::Zero();
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    bool any = false;
    for (const Contact& c : contacts_) {
      const double v_n = approach_speed(c);
      if (v_n >= 0.0) continue;
      const btVector3 j = c.n * (-(1.0 + c.e) * v_n * c.k_inv);  // on a; -j on b
      c.a->applyImpulse(j, c.r_a);
      c.b->applyImpulse(-j, c.r_b);
      if (c.a->getInvMass() == 0.0 && c.b->getUserIndex() >= first_obstacle_)
        static_impulse_W -= Vec3(j.x(), j.y(), j.z());
      if (c.b->getInvMass() == 0.0 && c.a->getUserIndex() >= first_obstacle_)
        static_impulse_W += Vec3(j.x(), j.y(), j.z());
      any = true;
    }
    if (!any) break;
  }
  return static_impulse_W;
}

}  // namespace cmasim
