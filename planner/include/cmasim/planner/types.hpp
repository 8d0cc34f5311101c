#pragma once
// Plain data through which the planner sees the world. Nothing here knows about Bullet, the
// engine or the renderer: the engine (or a kinematic test harness, or a depth sensor) fills it.
// Frames: W is the world frame (z up, origin at the arena's corner); O an obstacle's body frame.
// Units: SI throughout (m, s, m/s).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <span>

namespace cmasim::planner {

using Vec3 = Eigen::Vector3d;

// A vehicle as the planner sees it.
struct AgentState {
  Vec3 p_W = Vec3::Zero();  // position of the vehicle's centre [m]
  Vec3 v_W = Vec3::Zero();  // velocity [m/s]
  double radius = 0.0;      // radius of the vehicle's bounding sphere [m]
  int community = 0;        // index of the vehicle's community
};

enum class ObstacleShape : std::uint8_t { Sphere, Box, Cylinder };

// An obstacle as the planner sees it. Meshes reach the planner as their oriented bounding box.
struct ObstacleState {
  ObstacleShape shape = ObstacleShape::Sphere;
  Vec3 p_W = Vec3::Zero();                                   // centre [m]
  Vec3 v_W = Vec3::Zero();                                   // velocity of the centre [m/s]
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();  // orientation of O in W
  // Sphere: (r, r, r). Box: half sizes along O's axes. Cylinder: (r, r, h/2), axis along z_O.
  Vec3 half_extents_O = Vec3::Zero();
  double bounding_radius = 0.0;  // radius of a sphere about p_W that contains the obstacle [m]
  bool fixed = false;  // never moves (mass 0): part of the static geometry the guidance knows
};

// The axis-aligned arena box [min_W, max_W].
struct ArenaBounds {
  Vec3 min_W = Vec3::Zero();
  Vec3 max_W = Vec3::Zero();
};

// One consistent picture of the world. Every vehicle planned in a tick reads the same snapshot,
// and all setpoints are committed after all are computed, so results do not depend on order.
struct Snapshot {
  double t = 0.0;  // simulated time [s]
  std::span<const AgentState> agents;
  std::span<const ObstacleState> obstacles;
  ArenaBounds arena;
};

// What one community's planner is asked to do this tick.
struct CommunityTask {
  std::span<const int> members;   // indices into Snapshot::agents, in a fixed order
  std::span<const Vec3> goals_W;  // one goal per member (community goal + formation offset) [m]
  double tolerance = 0.25;        // a member within this distance of its goal has arrived [m]
};

// Outcomes are statuses, not errors.
enum class PlanStatus : std::uint8_t {
  Moving,    // flying toward the goal
  Arrived,   // inside the goal tolerance, holding
  Braking,   // slowing or waiting because an obstacle dominates
  Stalled,   // no progress detected; an escape is being tried
  Escaping,  // following an obstacle boundary to leave a local minimum
};

struct PlanOutput {
  Vec3 v_setpoint_W = Vec3::Zero();  // velocity setpoint [m/s], finite, |v| <= vmax
  PlanStatus status = PlanStatus::Moving;
};

}  // namespace cmasim::planner
