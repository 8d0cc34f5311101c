#pragma once
// The cooperative multi-agent (CMA) planner of the seed paper, with optional extensions.
//
// Per member, on one snapshot (outputs are written only to `out`, so the order in which members
// are computed cannot matter), the rule combines five unit vectors (a zero term stays zero):
//   t1 separation: sum of (p - p_j) over every other vehicle j closer than `allowance`. Vehicles
//      of other communities count too (the paper has one community; collisions between
//      communities are just as real).
//   t2 velocity matching: mean velocity of the other members of the community - v.
//   t3 centering: mean position of the other members - p.
//   t4 seeking: goal - p.
//   t5 obstacle avoidance: sum of (p - c_j) over the obstacles whose region contains p; the
//      region is the shape scaled about its centre c_j by W_j = field_weight * a_j.
//   v = vmax * s / |s|,  s = c1 t1 + c2 t2 + c3 t3 + c4 t4 + c5 t5   (v = 0 when s = 0).
//
// Dynamic fields (the paper's Algorithm 1, whose body is missing from the text; defined here):
//   paper:   a_j = 1 + motion_gain * (|v_j| - min_k |v_k|) / vmax
//            (each obstacle's field grows with how much faster it moves than the obstacle that
//            moved least this tick, measured in units of the vehicle speed limit);
//   closing: a_j = 1 + motion_gain * max(0, v_j . (p - c_j)/|p - c_j|) / vmax
//            (grows with the speed at which the obstacle approaches this vehicle; an obstacle
//            moving away or standing still keeps its plain field).
//   motion_gain = 0 gives a_j = 1 (static fields).
//
// Path optimisation:
//   interpolation: v*_{n+1} = (1 - r) v_{n+1} + r v_n, with v_n the previous setpoint.
//   Bezier (k = bezier_order >= 2): every k ticks the rule (with interpolation) is run k virtual
//   steps ahead from P_0 (other vehicles and obstacles frozen at the snapshot), giving the control
//   points P_0..P_k; P_0 of a curve is P_k of the previous one (unless the vehicle has drifted
//   more than vmax*dt away from it, then P_0 = p). Tick m = 0..k-1 of a curve outputs
//   v = (P((m+1)/k) - p) / dt, limited to vmax: the chord to the next curve point, which in
//   kinematic mode flies exactly through P(m/k).
//
// Extensions (on in `cma`, off in `cma-paper`; each has its own key):
//   real_bodies: a region contains p when the distance from p to the scaled shape is at most the
//     vehicle radius; repulsion points away from the nearest point of the obstacle itself;
//     separation uses surface distance |p - p_j| - r - r_j.
//   arrival: the speed is vmax * min(1, d_goal / braking_distance), except inside an obstacle's
//     field (a parked vehicle still dodges).
//   tie_break: repulsion from a neighbour or obstacle ahead (cosine c > 0 to the goal direction)
//     gains a sideways part 0.5 c |d| to the right of the goal direction.
//   goal_priority: the part of c2 t2 + c3 t3 that points against the goal is removed.
//   goal_clearance: a region that covers the goal shrinks to 0.9 x the goal's gauge (>= 1).
//   braking: for obstacles in range that move, the setpoint's miss distance within
//     braking_horizon is checked; if it is unsafe, half speed, waiting, side-stepping off the
//     obstacle's path and fleeing are tried in that order (status Braking).
//   surface_guard: inside an obstacle's field, the velocity loses any component toward the
//     obstacle's surface faster than the obstacle itself moves there; within allowance/2 (surface
//     distance) of another vehicle, any component toward it (applied in the rule and to the final
//     setpoint).
//   stall_escape: a stall (progress < stall_progress over stall_window) starts boundary
//     following (status Escaping): the vehicle keeps the nearest obstacle on its right at a
//     stand-off of allowance + radius from its surface (switching to whichever obstacle is
//     nearest), in the horizontal plane, until it is closer to the goal than where it stalled by
//     stall_progress and the goal direction points away from the followed surface (a Bug-style
//     leave condition). After 15 windows without leaving it tries the other way round.
//   evasion: a moving obstacle outside its field whose closest approach within braking_horizon
//     (at the vehicle's current velocity) is unsafe is a braking threat too; goal_clearance
//     never shrinks the field of an obstacle that closes in (a parked vehicle dodges it);
//     boundary following brakes for moving threats and follows only still obstacles.
//   guard_lag: the surface_guard band around another vehicle grows by closing speed x guard_lag.
//   guidance (geodesic): t4 points from p at the look-ahead point of the community's navigation
//     field (the next corner of the shortest path through the static geometry toward the
//     community's goal), until the member's own goal (the community's goal plus its formation
//     offset) is within the look-ahead reach and in sight: then straight at it. Progress for
//     stall detection is measured along the field's path (plus the offset). A fixed obstacle's
//     region is then a shell of guidance_margin / 2 (plus the vehicle radius) about its shape
//     rather than the shape scaled by W: the geodesic already routes around it, keeping the
//     vehicle radius plus about guidance_margin from it, and a long shelf scaled by W would cover
//     the aisle beside it. Members without a field (or cma-paper) seek the goal in a straight line.
//   arena_walls: each arena face (planar: each wall) is a static surface: within its shell (the
//     allowance, or guidance_margin / 2 for a guided member; plus the vehicle radius) it repels
//     along its normal and guards, and outside it the stopping guard applies, as for a fixed
//     obstacle.
// planar: z is dropped from every position, velocity, shape query and setpoint.
#include <array>
#include <vector>

#include "cmasim/planner/bezier.hpp"
#include "cmasim/planner/metrics.hpp"
#include "cmasim/planner/planner.hpp"
#include "cmasim/planner/spatial_hash.hpp"

namespace cmasim::planner {

class CmaPlanner final : public Planner {
 public:
  CmaPlanner(const PlannerConfig& config, int member_count);

  void plan(const Snapshot& snapshot, const CommunityTask& task, double dt,
            std::span<PlanOutput> out) override;
  std::string_view name() const override;
  void prepare(const ArenaBounds& /*arena*/, std::size_t agents, std::size_t obstacles) override {
    reserve(agents, obstacles);
  }
  void set_guidance(std::span<const NavigationField* const> fields) override;

  // Preallocates for a world of this size, so that even the first plan() allocates nothing.
  void reserve(std::size_t agents, std::size_t obstacles);

  // The five unit terms for member `slot` at position p_W with own velocity v_W, against the
  // snapshot of the last plan() call (the snapshot's storage must still be alive).
  struct Terms {
    Vec3 separation, alignment, cohesion, goal, obstacle;
  };
  Terms terms(int slot, const Vec3& p_W, const Vec3& v_W) const;

  const PlannerConfig& config() const { return config_; }

 private:
  static constexpr int kMaxThreats = 16;
  static constexpr int kMaxGuards = 16;
  struct Eval {                        // by-products of one rule evaluation
    Vec3 obstacle_sum = Vec3::Zero();  // raw t5 before normalisation
    bool in_field = false;
    // Moving obstacles whose field contains the vehicle, or (evasion) on a collision course.
    int threats[kMaxThreats];
    int threat_count = 0;
    bool has_threat(int j) const {
      for (int k = 0; k < threat_count; ++k)
        if (threats[k] == j) return true;
      return false;
    }
    // surface_guard: unit directions toward what is too close, and that thing's velocity.
    // A wall's guard is hard: it has the last word where guards conflict (an obstacle that
    // chases the vehicle toward a wall is then escaped by braking's side steps, not by
    // pressing into the wall).
    Vec3 guard_n[kMaxGuards];
    Vec3 guard_v[kMaxGuards];
    bool guard_hard[kMaxGuards];
    int guard_count = 0;
    void add_guard(const Vec3& n, const Vec3& v, bool hard = false) {
      if (guard_count < kMaxGuards) {
        guard_n[guard_count] = n;
        guard_hard[guard_count] = hard;
        guard_v[guard_count++] = v;
      }
    }
  };
  struct Member {
    Vec3 v_prev = Vec3::Zero();
    std::array<Vec3, kMaxBezierOrder + 1> ctrl;
    int curve_step = 0;
    bool curve_valid = false;
    StallDetector stall;
    bool escaping = false;
    double side = 1.0;
    double d_hit = 0.0, t_escape = 0.0;
    Vec3 n_wall = Vec3::Zero();
    int wall = -1;  // obstacle being followed
  };

  void prepare(const Snapshot& snapshot, const CommunityTask& task);
  // The member's goal, as one rule evaluation sees it.
  struct GoalView {
    Vec3 goal;                               // the goal point (flattened when planar)
    const NavigationField* field = nullptr;  // geodesic guidance toward it, if any
  };
  // A field leads to its community's goal; a member whose own goal (a formation offset away) is
  // within the field's look-ahead reach and in sight flies straight at it instead.
  bool own_goal_in_sight(const Vec3& x, const GoalView& g) const;
  // t4 from x: toward the field's look-ahead point, else straight at the goal.
  Vec3 goal_direction(const Vec3& x, const GoalView& g) const;
  // The distance left to the goal: along the geodesic with a field, else straight.
  double goal_distance(const Vec3& x, const GoalView& g) const;
  Terms compute_terms(int agent, const Vec3& x, const Vec3& v_own, const GoalView& g,
                      Eval* eval) const;
  Vec3 rule(int agent, const Vec3& x, const Vec3& v_own, const Vec3& v_prev, const GoalView& g,
            Eval* eval) const;
  Vec3 separation_sum(int agent, const Vec3& x, const Vec3& right, const Vec3& ahead,
                      Eval* eval) const;
  Vec3 guard(const Vec3& v, const Eval& eval) const;
  Vec3 obstacle_sum(int agent, const Vec3& x, const GoalView& g, const Vec3& right,
                    const Vec3& ahead, Eval* eval) const;
  // arena_walls: the repulsion of the arena faces within their shell, added to the t5 sum, and
  // their guards (in the field and, outside it, the stopping guard).
  Vec3 wall_sum(int agent, const Vec3& x, const GoalView& g, const Vec3& right, const Vec3& ahead,
                Eval* eval) const;
  // The arena's faces (planar: its four walls), face f lying across axis f / 2, at the low end for
  // even f: its count, its unit normal into the arena, and the distance of q from it.
  int arena_faces() const;
  static Vec3 face_normal(int f);
  double face_gap(const Vec3& q, int f) const;
  // How far a vehicle closing on a surface at `closing` [m/s] travels before it stops: the
  // stopping guard's band, guard_lag x s + s^2 / (2 max_accel).
  double stopping_distance(double closing) const;
  // The thickness of a static surface's region for a guided member: half the guidance margin,
  // inside the clearance its geodesic keeps (so the two never fight at a corner).
  double guided_shell() const;
  // surface_guard: a guard against obstacle j, outside the vehicle's field of it, when the
  // vehicle closes on its surface faster than it can stop there.
  void stopping_guard(int agent, const ObstacleState& o, int j, const Vec3& x, Eval* eval) const;
  // evasion: adds to eval's threats every moving obstacle outside the vehicle's fields whose
  // course, at the vehicle's current velocity, passes within the safe distance inside
  // braking_horizon.
  void add_course_threats(int agent, const Vec3& x, Eval* eval) const;
  Vec3 apply_braking(int agent, const Vec3& x, const Vec3& v_plan, const Eval& eval,
                     bool* braked) const;
  Vec3 escape_velocity(Member& m, int agent, const Vec3& x, const GoalView& g, double t);

  PlannerConfig config_;
  std::vector<Member> members_;
  double bern_[kMaxBezierOrder + 1][kMaxBezierOrder + 1] = {};  // [m][i] at t = m/k

  // Per tick, from the snapshot (sized once, reused).
  Snapshot snap_;  // spans into the caller's storage, valid during plan()
  double dt_ = 0.0;
  std::vector<Vec3> p_;  // agent positions (flattened when planar)
  std::vector<Vec3> v_;  // agent velocities
  std::vector<Vec3> obs_lo_, obs_hi_;
  // evasion: the box each moving obstacle can reach a vehicle from within braking_horizon (its
  // swept path grown by the safe distance and by what the vehicle can fly meanwhile).
  std::vector<Vec3> threat_lo_, threat_hi_;
  std::vector<Vec3> obs_c_, obs_v_;  // obstacle centres and velocities (flattened)
  std::vector<double> obs_amp_;      // paper: a_j; closing: unused
  std::vector<int> sorted_members_;
  std::vector<int> slot_agent_;                 // task.members of the last tick
  std::vector<Vec3> goal_;                      // goals of the last tick (flattened)
  std::vector<const NavigationField*> fields_;  // per slot: geodesic guidance, or nullptr
  ArenaBounds arena_;                           // of the last snapshot (flattened when planar)
  SpatialHash agent_hash_, obstacle_hash_, threat_hash_;
  // The boxes each obstacle hash was last built from.
  struct BuiltBoxes {
    std::vector<Vec3> lo, hi;
    double cell = 0.0;
    bool valid = false;
  };
  BuiltBoxes obstacle_built_, threat_built_;
  void build_if_changed(SpatialHash& hash, BuiltBoxes& built, std::span<const Vec3> lo,
                        std::span<const Vec3> hi, double cell);
  Vec3 sum_p_ = Vec3::Zero(), sum_v_ = Vec3::Zero();
  int community_size_ = 0;
  double r_max_ = 0.0;
  double sep_reach_ = 0.0;
};

}  // namespace cmasim::planner
