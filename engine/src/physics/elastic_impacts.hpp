#pragma once
// Pairwise Newton impacts between obstacles (and the arena), resolved before Bullet's solver.
//
// Why: Bullet's sequential-impulse solver gives every contact the restitution target computed
// from the velocities before the solve, and solves all contacts of an island together. For one
// contact with e = 1 that is exact, but for simultaneous contacts (a body touching two others, a
// box face flat on a wall, a sphere on an edge of a triangle mesh) the joint solution gains or
// loses kinetic energy: up to 13 % in 20 s in dense obstacle gases. Here each touching pair
// gets one impulse at a time, computed from the velocities as they are, until no pair
// approaches (collision processing as in Guendelman, Bridson & Fedkiw 2003). Each such impulse
// conserves kinetic energy exactly when e = 1. Bullet's solver then finds no approaching
// obstacle contact and adds no restitution; it still does friction, drones and penetration
// recovery (split impulse: positions only).
#include <btBulletDynamicsCommon.h>

#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

class ElasticImpacts {
 public:
  // Bodies whose user index lies in [1, first_obstacle_index) are drones and are left to
  // Bullet's solver; user index 0 is the arena. Room for `expected_pairs` touching pairs is
  // reserved up front, so a step allocates nothing unless a crowd exceeds it.
  ElasticImpacts(int first_obstacle_index, int expected_pairs)
      : first_obstacle_(first_obstacle_index) {
    contacts_.reserve(expected_pairs);
  }

  // Resolves the approaching contacts of the dispatcher's current manifolds, for a solver step
  // of dt [s] (external forces of that step count towards the approach velocity, as in
  // Bullet's solver). Returns the impulse [N s] that static bodies applied to moving obstacles.
  Vec3 resolve(btDispatcher& dispatcher, double dt);

  // Upper bound on passes over the contacts: a chain of k touching bodies needs about k.
  // Whatever still approaches after it is left to Bullet's simultaneous solve.
  static constexpr int kMaxPasses = 64;

 private:
  // One touching pair, reduced to a single contact (see resolve() for which point and normal).
  struct Contact {
    btRigidBody* a;
    btRigidBody* b;
    btVector3 r_a, r_b;  // contact point relative to each centre of mass [m]
    btVector3 n;         // unit normal, from b towards a
    double e;            // combined restitution
    double k_inv;        // 1 / (effective inverse mass along n) [kg]
  };

  bool is_drone(const btRigidBody& body) const {
    return body.getUserIndex() > 0 && body.getUserIndex() < first_obstacle_;
  }
  // Normal velocity of a relative to b at the contact [m/s], negative when approaching.
  double approach_speed(const Contact& c) const;

  int first_obstacle_;
  double dt_ = 0.0;
  std::vector<Contact> contacts_;  // reused: capacity survives steps
};

// Bullet's world with ElasticImpacts run right before each solve (after collision detection).
class ImpactDynamicsWorld final : public btDiscreteDynamicsWorld {
 public:
  ImpactDynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                      btConstraintSolver* solver, btCollisionConfiguration* config,
                      int first_obstacle_index, int expected_pairs)
      : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, config),
        impacts_(first_obstacle_index, expected_pairs) {}

  void solveConstraints(btContactSolverInfo& info) override {
    last_static_impulse_W_ = impacts_.resolve(*getDispatcher(), info.m_timeStep);
    btDiscreteDynamicsWorld::solveConstraints(info);
  }

  // What ElasticImpacts::resolve returned in the last step.
  const Vec3& last_static_impulse() const { return last_static_impulse_W_; }

 private:
  ElasticImpacts impacts_;
  Vec3 last_static_impulse_W_ = Vec3::Zero();
};

}  // namespace cmasim
