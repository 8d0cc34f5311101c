#pragma once
// BulletWorld: the engine's only window onto Bullet. It builds the arena, obstacles and drone
// bodies from a WorldSpec with the settings that keep collisions elastic (see the .cpp), and
// exposes plain Eigen data. Private to the engine: nothing outside engine/src includes it.
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

class btRigidBody;
class btCollisionShape;
class btDefaultCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btSequentialImpulseConstraintSolver;
class btTriangleIndexVertexArray;

namespace cmasim {

class ImpactDynamicsWorld;

// Every body's user index: 0 is the arena (all six walls), then drones, then obstacles.
struct BodyId {
  static constexpr int kArena = 0;
  static int drone(int i) { return 1 + i; }
  static int obstacle(int i, int drone_count) { return 1 + drone_count + i; }
};

class BulletWorld {
 public:
  explicit BulletWorld(const WorldSpec& spec);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // Reads a drone's pose and velocities, and its orientation as the matrix Bullet integrates
  // (the controller's input; cheaper than converting the quaternion back).
  void read_drone(int i, DroneState& s, Eigen::Matrix3d& R_WB) const;
  void read_obstacle(int i, ObstacleState& s) const;

  // Adds a force [N] through the drone's centre of mass and a torque [N m] about it, both in
  // world axes. Accumulated until the next step.
  void apply_drone_wrench(int i, const Vec3& f_W, const Vec3& tau_W);

  // Advances the world by h seconds: one Bullet step of h, or several substeps (each exactly
  // one internal step) when a moving obstacle would otherwise travel more than a quarter of
  // its smallest half-extent in one step. The count is re-chosen before each substep for the
  // rest of the step (at most kMaxSubsteps in all; drones rely on CCD). Fast small bodies then
  // collide by ordinary, elastic contacts instead of Bullet's continuous collision response,
  // which stops them dead. Contacts between obstacles (and the arena) are resolved pairwise by
  // ElasticImpacts before Bullet's solver runs. Drone wrenches are held over the substeps.
  void step(double h);
  static constexpr int kMaxSubsteps = 64;
  // Substeps taken by the last step().
  int last_substeps() const { return last_substeps_; }

  // Sorted keys (lo << 32 | hi, by BodyId) of every body pair touching now. Reuses `keys`.
  void touching_pairs(std::vector<std::uint64_t>& keys) const;

  // The deepest interpenetration of every moving body now; out[k] is body k in the numbering
  // drones first, then obstacles (BodyId - 1). Bodies touching nothing get depth 0.
  void deepest_penetrations(std::span<BodyPenetration> out) const;
  // Impulse [N s] that static bodies (arena walls, static obstacles) applied to the moving
  // obstacles during the last step (all its substeps), summed over every contact point, world
  // axes. Summing costs a pass over the contacts per substep, so it starts with the first call
  // (invariant checkers call it before the first step); until then it returns zero.
  Vec3 static_impulse_on_obstacles() const;

  // Kinetic energy of the obstacles (translation + rotation) [J] and their linear momentum.
  double obstacle_kinetic_energy() const;
  Vec3 obstacle_momentum() const;
  double obstacle_mass(int i) const;

  // True if any body has been put to sleep (it never should be).
  bool any_body_asleep() const;
  int drone_count() const { return static_cast<int>(drones_.size()); }
  int obstacle_count() const { return static_cast<int>(obstacles_.size()); }

 private:
  btRigidBody* add_body(btCollisionShape* shape, double mass, const Vec3& inertia, const Vec3& p_W,
                        const Quat& q_W, int user_index, bool gravity, double restitution,
                        double friction);
  btCollisionShape* make_obstacle_shape(const ObstacleSpec& o, bool is_static);
  btCollisionShape* make_drone_shape(const VehicleModel& m);
  void substep(double h);
  Vec3 static_impulse_of_last_substep()
      const;  // one Bullet step of h, then the exact free rotation of tumblers

  const WorldSpec& spec_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<ImpactDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btTriangleIndexVertexArray>> mesh_arrays_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;  // owns every body (walls included)
  std::vector<btRigidBody*> drones_;
  std::vector<btRigidBody*> obstacles_;
  // Moving obstacles whose inertia is not isotropic: their free rotation is integrated by
  // free_rotation_step() instead of Bullet's (dissipative) implicit gyroscopic step.
  struct Tumbler {
    btRigidBody* body;
    Vec3 inertia_B;  // principal moments [kg m^2]
    Quat q_before;   // orientation before the current step
  };
  std::vector<Tumbler> tumblers_;
  // Per moving obstacle, 1 / (a quarter of its smallest half-extent)^2 [1/m^2], for choosing
  // substeps.
  std::vector<std::pair<btRigidBody*, double>> moving_;
  std::vector<Vec3> drone_force_W_, drone_torque_W_;  // held over the substeps of a step
  int last_substeps_ = 1;
  mutable bool tracking_impulse_ = false;
  Vec3 static_impulse_W_ = Vec3::Zero();
};

// Checks at start-up that the Bullet library matches the headers' precision: a sphere's
// inertia must be 0.4 m r^2. Throws std::runtime_error otherwise.
void check_bullet_precision();

}  // namespace cmasim
