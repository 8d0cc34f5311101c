#include "cmasim/planner/cma_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cmasim/planner/guidance.hpp"
#include "cmasim/planner/obstacle_geometry.hpp"

namespace cmasim::planner {
namespace {

constexpr double kTiny = 1e-12;

// Half the allowance: the shell a vehicle keeps around its body toward another vehicle
// (surface_guard), toward an obstacle on a collision course with it (braking, evasion), and
// about an obstacle whose boundary it follows (stall_escape).
double guard_shell(const PlannerConfig& c) {
  return 0.5 * c.allowance;
}

Vec3 unit_or_zero(const Vec3& v) {
  const double n = v.norm();
  return n > kTiny && std::isfinite(n) ? Vec3(v / n) : Vec3::Zero();
}

// To the right of `dir` seen from above (z up); for a vertical dir, right of it about x.
Vec3 right_of(const Vec3& dir) {
  Vec3 r = dir.cross(Vec3::UnitZ());
  if (r.squaredNorm() < 1e-18) r = dir.cross(Vec3::UnitX());
  return unit_or_zero(r);
}

Vec3 limit(const Vec3& v, double vmax) {
  const double n = v.norm();
  return n > vmax ? Vec3(v * (vmax / n)) : v;
}

}  // namespace

CmaPlanner::CmaPlanner(const PlannerConfig& config, int member_count) : config_(config) {
  members_.resize(static_cast<std::size_t>(std::max(0, member_count)));
  for (Member& m : members_) m.stall.configure(config_.stall_window, config_.stall_progress);
  sorted_members_.reserve(members_.size());
  slot_agent_.reserve(members_.size());
  goal_.reserve(members_.size());
  const int k = std::clamp(config_.bezier_order, 0, kMaxBezierOrder);
  config_.bezier_order = k;
  if (k >= 2)
    for (int m = 0; m <= k; ++m) bernstein_weights(k, static_cast<double>(m) / k, bern_[m]);
}

void CmaPlanner::set_guidance(std::span<const NavigationField* const> fields) {
  fields_.assign(fields.begin(), fields.end());
  if (config_.guidance != GuidanceMode::Geodesic) fields_.clear();
}

bool CmaPlanner::own_goal_in_sight(const Vec3& x, const GoalView& g) const {
  const NavigationField& f = *g.field;
  if (g.goal == flatten(f.goal_W(), config_.planar)) return false;  // the field is its own
  const double reach = f.lookahead_reach();
  if ((g.goal - x).squaredNorm() > reach * reach) return false;
  const GuidanceGrid& grid = f.grid();
  const std::int64_t c = grid.cell_of(g.goal);
  return c >= 0 && grid.line_of_sight(x, g.goal, grid.blocked(c));
}

Vec3 CmaPlanner::goal_direction(const Vec3& x, const GoalView& g) const {
  Vec3 point;
  if (g.field != nullptr && !own_goal_in_sight(x, g) && g.field->lookahead(x, &point)) {
    const Vec3 d = unit_or_zero(flatten(point, config_.planar) - x);
    if (d.squaredNorm() > 0.0) return d;
  }
  return unit_or_zero(g.goal - x);
}

double CmaPlanner::goal_distance(const Vec3& x, const GoalView& g) const {
  if (g.field != nullptr && !own_goal_in_sight(x, g)) {
    // Via the field's goal: an upper bound of the member's own geodesic, which only drops
    // when its own goal comes into sight (a drop never looks like a stall).
    const double d = g.field->distance_at(x);
    if (std::isfinite(d)) return d + (g.goal - flatten(g.field->goal_W(), config_.planar)).norm();
  }
  return (g.goal - x).norm();
}

std::string_view CmaPlanner::name() const {
  return config_.type == PlannerType::CmaPaper ? "cma-paper" : "cma";
}

void CmaPlanner::reserve(std::size_t agents, std::size_t obstacles) {
  p_.reserve(agents);
  v_.reserve(agents);
  obs_lo_.reserve(obstacles);
  obs_hi_.reserve(obstacles);
  obs_c_.reserve(obstacles);
  obs_v_.reserve(obstacles);
  obs_amp_.reserve(obstacles);
  agent_hash_.reserve(agents, agents, std::max<std::size_t>(1024, 4 * agents));
  obstacle_hash_.reserve(obstacles, 64 * obstacles + 1024,
                         std::max<std::size_t>(1024, 4 * obstacles));
  threat_lo_.reserve(obstacles);
  threat_hi_.reserve(obstacles);
  for (BuiltBoxes* b : {&obstacle_built_, &threat_built_}) {
    b->lo.reserve(obstacles);
    b->hi.reserve(obstacles);
  }
  threat_hash_.reserve(obstacles, 64 * obstacles + 1024,
                       std::max<std::size_t>(1024, 4 * obstacles));
}

void CmaPlanner::prepare(const Snapshot& s, const CommunityTask& task) {
  const bool planar = config_.planar;
  arena_ = {flatten(s.arena.min_W, planar), flatten(s.arena.max_W, planar)};
  const std::size_t n = s.agents.size();
  p_.resize(n);
  v_.resize(n);
  r_max_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    p_[i] = flatten(s.agents[i].p_W, planar);
    v_[i] = flatten(s.agents[i].v_W, planar);
    r_max_ = std::max(r_max_, s.agents[i].radius);
  }
  const bool sep_on = config_.weights.separation > 0.0 && config_.allowance > 0.0;
  sep_reach_ = config_.allowance + (config_.real_bodies ? 2.0 * r_max_ : 0.0);
  if (sep_on) agent_hash_.build_points(p_, std::max(sep_reach_, 1e-3), planar);

  // Community sums in a canonical (index) order: the result does not depend on member order.
  sorted_members_.assign(task.members.begin(), task.members.end());
  std::sort(sorted_members_.begin(), sorted_members_.end());
  sum_p_.setZero();
  sum_v_.setZero();
  community_size_ = 0;
  for (int a : sorted_members_) {
    if (a < 0 || static_cast<std::size_t>(a) >= n) continue;
    sum_p_ += p_[a];
    sum_v_ += v_[a];
    ++community_size_;
  }

  // Obstacles: amplification and the box each region can reach this tick.
  const std::size_t m = s.obstacles.size();
  obs_lo_.resize(m);
  obs_hi_.resize(m);
  obs_c_.resize(m);
  obs_v_.resize(m);
  obs_amp_.resize(m);
  double s_min = 0.0;
  bool first = true;
  for (std::size_t j = 0; j < m; ++j) {
    obs_c_[j] = flatten(s.obstacles[j].p_W, planar);
    obs_v_[j] = flatten(s.obstacles[j].v_W, planar);
    const double sp = obs_v_[j].norm();
    if (first || sp < s_min) s_min = sp;
    first = false;
  }
  const double gain = config_.motion_gain / config_.vmax;
  double radius_sum = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    const double sp = obs_v_[j].norm();
    // Paper: exact factor. Closing: the factor is at most this bound (closing speed <= |v_j|).
    obs_amp_[j] = 1.0 + gain * (config_.motion_mode == MotionMode::Paper ? sp - s_min : sp);
    const double reach = s.obstacles[j].bounding_radius * config_.field_weight * obs_amp_[j] +
                         (config_.real_bodies ? r_max_ : 0.0);
    radius_sum += reach;
    obs_lo_[j] = obs_c_[j] - Vec3::Constant(reach);
    obs_hi_[j] = obs_c_[j] + Vec3::Constant(reach);
  }
  if (m > 0 && config_.weights.obstacle > 0.0)
    build_if_changed(obstacle_hash_, obstacle_built_, obs_lo_, obs_hi_,
                     std::max(2.0 * radius_sum / m, 1e-3));
  else
    build_if_changed(obstacle_hash_, obstacle_built_, {}, {}, 1.0);

  // evasion looks for collision courses beyond the fields: a sphere at twice vmax crosses a
  // field in a fraction of braking_horizon, too late to step aside once it is inside.
  threat_lo_.resize(m);
  threat_hi_.resize(m);
  const double horizon = config_.braking_horizon;
  double threat_sum = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    const Vec3& c = obs_c_[j];
    if (obs_v_[j].squaredNorm() <= kTiny) {
      threat_lo_[j] = threat_hi_[j] = c;  // still: never a course threat
      continue;
    }
    const Vec3 end = c + horizon * obs_v_[j];
    const double pad =
        s.obstacles[j].bounding_radius + r_max_ + guard_shell(config_) + horizon * config_.vmax;
    threat_lo_[j] = c.cwiseMin(end) - Vec3::Constant(pad);
    threat_hi_[j] = c.cwiseMax(end) + Vec3::Constant(pad);
    threat_sum += 0.5 * (threat_hi_[j] - threat_lo_[j]).maxCoeff();
  }
  if (m > 0 && config_.weights.obstacle > 0.0 && config_.evasion && config_.braking)
    build_if_changed(threat_hash_, threat_built_, threat_lo_, threat_hi_,
                     std::max(2.0 * threat_sum / m, 1e-3));
  else
    build_if_changed(threat_hash_, threat_built_, {}, {}, 1.0);
}

void CmaPlanner::build_if_changed(SpatialHash& hash, BuiltBoxes& built, std::span<const Vec3> lo,
                                  std::span<const Vec3> hi, double cell) {
  // The same boxes give the same hash: among still obstacles (a grid map's window between two
  // cell changes of the vehicle) it is not rebuilt every tick.
  if (built.valid && cell == built.cell &&
      std::equal(lo.begin(), lo.end(), built.lo.begin(), built.lo.end()) &&
      std::equal(hi.begin(), hi.end(), built.hi.begin(), built.hi.end()))
    return;
  hash.build_boxes(lo, hi, cell, config_.planar);
  built.lo.assign(lo.begin(), lo.end());
  built.hi.assign(hi.begin(), hi.end());
  built.cell = cell;
  built.valid = true;
}

void CmaPlanner::stopping_guard(int agent, const ObstacleState& o, int j, const Vec3& x,
                                Eval* eval) const {
  if (!eval || !config_.surface_guard || !(config_.guard_lag > 0.0)) return;
  const bool planar = config_.planar;
  Vec3 d = x - flatten(closest_point_on_shape(o, x, 1.0, planar), planar);
  if (planar) d.z() = 0.0;
  const double dist = d.norm();
  if (!(dist > 0.0)) return;
  const Vec3 toward = -d / dist;
  const double closing = (v_[agent] - obs_v_[j]).dot(toward);
  if (!(closing > 0.0)) return;
  // The vehicle lags its setpoint by about guard_lag and then decelerates at about max_accel:
  // within that distance of the surface, stop closing on it now (a thin, goal-shrunk field
  // would otherwise be entered too fast to stop).
  const double r_a = config_.real_bodies ? snap_.agents[agent].radius : 0.0;
  if (dist - r_a < stopping_distance(closing)) eval->add_guard(toward, obs_v_[j]);
}

void CmaPlanner::add_course_threats(int agent, const Vec3& x, Eval* eval) const {
  const double r_a = snap_.agents[agent].radius;
  const Vec3& v_a = v_[agent];
  const double horizon = config_.braking_horizon;
  threat_hash_.for_each_at(x, [&](int j) {
    if (eval->threat_count >= kMaxThreats || obs_v_[j].squaredNorm() <= kTiny ||
        eval->has_threat(j))
      return;
    const Vec3 dc = obs_c_[j] - x;
    const Vec3 w = obs_v_[j] - v_a;
    const double ww = w.squaredNorm();
    const double tau = ww > kTiny ? std::clamp(-dc.dot(w) / ww, 0.0, horizon) : 0.0;
    const double safe = snap_.obstacles[j].bounding_radius + r_a + guard_shell(config_);
    if ((dc + tau * w).squaredNorm() < safe * safe) eval->threats[eval->threat_count++] = j;
  });
}

Vec3 CmaPlanner::separation_sum(int agent, const Vec3& x, const Vec3& right, const Vec3& ahead,
                                Eval* eval) const {
  Vec3 sum = Vec3::Zero();
  const double r_a = snap_.agents[agent].radius;
  const bool real = config_.real_bodies;
  const double allowance = config_.allowance;
  const Vec3 reach = Vec3::Constant(sep_reach_);
  agent_hash_.for_each_in_box(x - reach, x + reach, [&](int j) {
    if (j == agent) return;
    Vec3 d = x - p_[j];
    const double dist = d.norm();
    const double gap = real ? dist - r_a - snap_.agents[j].radius : dist;
    if (!(gap < allowance)) return;
    // The guard band grows with the closing speed: a real vehicle needs time to stop.
    const double closing = config_.guard_lag > 0.0 && dist > 0.0
                               ? std::max(0.0, -(v_[agent] - v_[j]).dot(d) / dist)
                               : 0.0;
    if (eval && dist > 0.0 && gap < guard_shell(config_) + config_.guard_lag * closing)
      eval->add_guard(-d / dist, Vec3::Zero());
    if (config_.soft_flock) {
      // Unit push weighted from 0 at the allowance boundary to 1 at contact.
      if (!(dist > 0.0)) return;
      d *= std::clamp((allowance - gap) / allowance, 0.0, 1.0) / dist;
    }
    if (config_.tie_break && dist > 0.0) {
      const double c = -d.dot(ahead) / d.norm();  // > 0: the neighbour is ahead
      if (c > 0.0) d += (0.5 * c * d.norm()) * right;
    }
    sum += d;
  });
  return sum;
}

Vec3 CmaPlanner::obstacle_sum(int agent, const Vec3& x, const GoalView& g, const Vec3& right,
                              const Vec3& ahead, Eval* eval) const {
  const Vec3& goal = g.goal;
  Vec3 sum = config_.arena_walls ? wall_sum(agent, x, g, right, ahead, eval) : Vec3::Zero();
  const bool planar = config_.planar;
  const bool real = config_.real_bodies;
  const double r_a = real ? snap_.agents[agent].radius : 0.0;
  const double gain = config_.motion_gain / config_.vmax;
  obstacle_hash_.for_each_at(x, [&](int j) {
    const ObstacleState& o = snap_.obstacles[j];
    double a = obs_amp_[j];
    if (config_.motion_mode == MotionMode::Closing) {
      const Vec3 u = unit_or_zero(x - obs_c_[j]);
      a = 1.0 + gain * std::max(0.0, obs_v_[j].dot(u));
    }
    if (o.fixed && g.field != nullptr) {
      // Guided: a fixed obstacle's region is a thin shell about its surface, shrunk
      // (goal_clearance) so that it never covers the goal.
      double shell = guided_shell();
      if (config_.goal_clearance)
        shell = std::min(shell, 0.9 * (distance_to_shape(o, goal, 1.0, planar) - r_a));
      if (!(distance_to_shape(o, x, 1.0, planar) <= r_a + std::max(0.0, shell)))
        return stopping_guard(agent, o, j, x, eval);
    } else {
      double scale = config_.field_weight * a;
      auto contains = [&](const Vec3& q, double sc) {
        return real ? distance_to_shape(o, q, sc, planar) <= r_a : shape_gauge(o, q, planar) <= sc;
      };
      // An obstacle outside its (possibly goal-shrunk) field may still be a course threat:
      // add_course_threats, after this loop, finds those.
      if (!contains(x, scale)) return stopping_guard(agent, o, j, x, eval);
      // evasion: the goal does not shield a vehicle from an obstacle that closes in on it.
      const bool closing = config_.evasion && obs_v_[j].dot(x - obs_c_[j]) > 0.0;
      if (config_.goal_clearance && !closing && contains(goal, scale)) {
        scale = std::max(1.0, 0.9 * shape_gauge(o, goal, planar));
        if (!contains(x, scale)) return stopping_guard(agent, o, j, x, eval);
      }
    }
    Vec3 d = x - obs_c_[j];
    if (real) {
      const Vec3 from_surface = x - flatten(closest_point_on_shape(o, x, 1.0, planar), planar);
      if (from_surface.squaredNorm() > kTiny) d = from_surface;
    }
    if (planar) d.z() = 0.0;
    const double dist = d.norm();
    if (eval && dist > 0.0) eval->add_guard(-d / dist, obs_v_[j]);
    if (config_.tie_break && dist > 0.0) {
      const double c = -d.dot(ahead) / dist;
      if (c > 0.0) d += (0.5 * c * dist) * right;
    }
    sum += d;
    if (eval) {
      eval->in_field = true;
      eval->obstacle_sum += x - obs_c_[j];
      if (obs_v_[j].squaredNorm() > kTiny && eval->threat_count < kMaxThreats)
        eval->threats[eval->threat_count++] = j;
    }
  });
  if (eval && config_.evasion) add_course_threats(agent, x, eval);
  return sum;
}

double CmaPlanner::stopping_distance(double closing) const {
  // The vehicle lags its setpoint by about guard_lag, then decelerates at about max_accel.
  double d = config_.guard_lag * closing;
  if (config_.max_accel > 0.0) d += closing * closing / (2.0 * config_.max_accel);
  return d;
}

int CmaPlanner::arena_faces() const {
  return config_.planar ? 4 : 6;
}

Vec3 CmaPlanner::face_normal(int f) {
  Vec3 n = Vec3::Zero();
  n[f / 2] = f % 2 == 0 ? 1.0 : -1.0;
  return n;
}

double CmaPlanner::face_gap(const Vec3& q, int f) const {
  const int axis = f / 2;
  return f % 2 == 0 ? q[axis] - arena_.min_W[axis] : arena_.max_W[axis] - q[axis];
}

double CmaPlanner::guided_shell() const {
  return 0.5 * config_.guidance_margin;
}

Vec3 CmaPlanner::wall_sum(int agent, const Vec3& x, const GoalView& g, const Vec3& right,
                          const Vec3& ahead, Eval* eval) const {
  const Vec3& goal = g.goal;
  Vec3 sum = Vec3::Zero();
  const double r_a = config_.real_bodies ? snap_.agents[agent].radius : 0.0;
  for (int f = 0; f < arena_faces(); ++f) {
    const Vec3 n = face_normal(f);
    const double dist = face_gap(x, f);
    double shell = g.field != nullptr ? guided_shell() : config_.allowance;
    if (config_.goal_clearance) shell = std::min(shell, 0.9 * (face_gap(goal, f) - r_a));
    if (dist > r_a + std::max(0.0, shell)) {
      // Outside the face's field: the stopping guard, as for a fixed obstacle's surface.
      const double closing = -v_[agent].dot(n);
      if (eval && config_.surface_guard && config_.guard_lag > 0.0 && closing > 0.0) {
        if (dist - r_a < stopping_distance(closing)) eval->add_guard(-n, Vec3::Zero(), true);
      }
      continue;
    }
    // From the surface, as for a fixed obstacle (at least a little, so it always points away).
    Vec3 d = std::max(dist, 1e-6) * n;
    if (config_.tie_break) {
      const double c = -n.dot(ahead);
      if (c > 0.0) d += (0.5 * c * d.norm()) * right;
    }
    sum += d;
    if (eval) {
      eval->add_guard(-n, Vec3::Zero(), true);
      eval->in_field = true;
      eval->obstacle_sum += (r_a + config_.allowance) * n;
    }
  }
  return sum;
}

CmaPlanner::Terms CmaPlanner::compute_terms(int agent, const Vec3& x, const Vec3& v_own,
                                            const GoalView& goal, Eval* eval) const {
  Terms t;
  const CmaWeights& w = config_.weights;
  t.goal = goal_direction(x, goal);
  const Vec3 right = config_.tie_break ? right_of(t.goal) : Vec3::Zero();
  const bool soft = config_.soft_flock;
  t.separation = w.separation > 0.0 && config_.allowance > 0.0
                     ? (soft ? limit(separation_sum(agent, x, right, t.goal, eval), 1.0)
                             : unit_or_zero(separation_sum(agent, x, right, t.goal, eval)))
                     : Vec3::Zero();
  const int others = community_size_ - 1;
  if (others > 0 && soft) {
    // Magnitudes grow continuously from zero: velocity matching with the velocity difference in
    // units of vmax; centering with the distance beyond one allowance from the others' centre,
    // reaching 1 at two allowances.
    t.alignment = limit(((sum_v_ - v_[agent]) / others - v_own) / config_.vmax, 1.0);
    const Vec3 to_centre = (sum_p_ - p_[agent]) / others - x;
    const double e = to_centre.norm();
    const double reach = std::max(config_.allowance, 1e-3);
    t.cohesion =
        e > reach ? Vec3(to_centre * (std::min(1.0, (e - reach) / reach) / e)) : Vec3::Zero();
  } else if (others > 0) {
    t.alignment = unit_or_zero((sum_v_ - v_[agent]) / others - v_own);
    t.cohesion = unit_or_zero((sum_p_ - p_[agent]) / others - x);
  } else {
    t.alignment.setZero();
    t.cohesion.setZero();
  }
  t.obstacle = w.obstacle > 0.0 ? unit_or_zero(obstacle_sum(agent, x, goal, right, t.goal, eval))
                                : Vec3::Zero();
  return t;
}

CmaPlanner::Terms CmaPlanner::terms(int slot, const Vec3& p_W, const Vec3& v_W) const {
  const int agent = slot_agent_[slot];
  const GoalView g{goal_[slot],
                   static_cast<std::size_t>(slot) < fields_.size() ? fields_[slot] : nullptr};
  return compute_terms(agent, flatten(p_W, config_.planar), flatten(v_W, config_.planar), g,
                       nullptr);
}

Vec3 CmaPlanner::guard(const Vec3& v_in, const Eval& e) const {
  // Two sweeps of projections: enough for a corner, where two constraints meet; then the hard
  // (wall) guards once more.
  Vec3 v = v_in;
  for (int sweep = 0; sweep < 3; ++sweep)
    for (int k = 0; k < e.guard_count; ++k) {
      if (sweep == 2 && !e.guard_hard[k]) continue;  // the walls have the last word
      const double approach = (v - e.guard_v[k]).dot(e.guard_n[k]);
      if (approach > 0.0) v -= approach * e.guard_n[k];
    }
  return v;
}

Vec3 CmaPlanner::rule(int agent, const Vec3& x, const Vec3& v_own, const Vec3& v_prev,
                      const GoalView& g, Eval* eval_out) const {
  const Vec3& goal = g.goal;
  Eval local;
  Eval* eval = eval_out ? eval_out : &local;
  const Terms t = compute_terms(agent, x, v_own, g, eval);
  const CmaWeights& w = config_.weights;
  Vec3 flock = w.alignment * t.alignment + w.cohesion * t.cohesion;
  if (config_.goal_priority && w.goal > 0.0) {
    const double k = flock.dot(t.goal);
    if (k < 0.0) flock -= k * t.goal;
  }
  const Vec3 s = w.separation * t.separation + flock + w.goal * t.goal + w.obstacle * t.obstacle;
  double speed = config_.vmax;
  // Arrival slows down near the goal, but never while dodging an obstacle.
  if (config_.arrival && !eval->in_field)
    speed *= std::min(1.0, (goal - x).norm() / config_.braking_distance);
  const Vec3 v = unit_or_zero(s) * speed;
  const double r = config_.interpolation;
  Vec3 out = r > 0.0 ? Vec3((1.0 - r) * v + r * v_prev) : v;
  if (config_.surface_guard && eval) out = limit(guard(out, *eval), config_.vmax);
  return out;
}

Vec3 CmaPlanner::apply_braking(int agent, const Vec3& x, const Vec3& v_plan, const Eval& eval,
                               bool* braked) const {
  *braked = false;
  if (eval.threat_count == 0) return v_plan;
  const double r_a = snap_.agents[agent].radius;
  const double horizon = config_.braking_horizon;
  // Smallest margin (miss distance - safe distance) over the moving threats if we fly at vc.
  auto margin = [&](const Vec3& vc) {
    double worst = std::numeric_limits<double>::infinity();
    for (int k = 0; k < eval.threat_count; ++k) {
      const int j = eval.threats[k];
      const Vec3 d = obs_c_[j] - x;
      const Vec3 w = obs_v_[j] - vc;
      const double ww = w.squaredNorm();
      const double tau = ww > kTiny ? std::clamp(-d.dot(w) / ww, 0.0, horizon) : 0.0;
      const double miss = (d + tau * w).norm();
      const double safe = snap_.obstacles[j].bounding_radius + r_a + guard_shell(config_);
      worst = std::min(worst, miss - safe);
    }
    return worst;
  };
  // What the vehicle will fly: the guard may ask for more than vmax (to keep pace with an
  // obstacle that recedes or chases), and the final limit takes it back to vmax.
  const double vmax = config_.vmax;
  // arena_walls: the plan and every candidate must also be able to stop short of each arena face
  // they close on (within guard_lag x s + s^2 / (2 max_accel) at closing speed s, as the stopping
  // guard): a threat that drives the vehicle toward a wall (its guard and the wall's conflict)
  // is escaped sideways, and a side step never ends in a wall.
  const auto wall_margin = [&](const Vec3& vc) {
    double worst = std::numeric_limits<double>::infinity();
    if (!config_.arena_walls) return worst;
    for (int f = 0; f < arena_faces(); ++f) {
      const double closing = -vc.dot(face_normal(f));
      if (closing > 0.0) worst = std::min(worst, face_gap(x, f) - r_a - stopping_distance(closing));
    }
    return worst;
  };
  const Vec3 v_fly = limit(v_plan, vmax);
  const double plan_margin = std::min(margin(v_fly), wall_margin(v_fly));
  if (plan_margin >= 0.0) return v_plan;
  // The fastest threat decides the side-step directions: off its line of motion. Fleeing along
  // that line never works against an obstacle faster than vmax.
  int fast = eval.threats[0];
  for (int k = 1; k < eval.threat_count; ++k)
    if (obs_v_[eval.threats[k]].squaredNorm() > obs_v_[fast].squaredNorm()) fast = eval.threats[k];
  const Vec3 u = unit_or_zero(obs_v_[fast]);
  Vec3 off = x - obs_c_[fast];
  off -= off.dot(u) * u;
  if (config_.planar) off.z() = 0.0;
  Vec3 side = unit_or_zero(off);
  if (side.squaredNorm() == 0.0) side = right_of(u);
  // The second side direction, across both (none when planar: it would leave the plane).
  const Vec3 across = config_.planar ? Vec3::Zero() : unit_or_zero(u.cross(side));
  const Vec3 ahead = unit_or_zero(v_fly);
  const Vec3 candidates[9] = {0.5 * v_fly,
                              Vec3::Zero(),
                              vmax * side,
                              vmax * unit_or_zero(side + ahead),
                              vmax * unit_or_zero(side + across),
                              vmax * unit_or_zero(side - across),
                              vmax * across,
                              -vmax * across,
                              vmax * unit_or_zero(eval.obstacle_sum)};
  // A safe candidate closest to the plan; if none is safe, the one that misses by the most.
  Vec3 best = v_fly;
  double best_margin = plan_margin;
  double best_change = std::numeric_limits<double>::infinity();
  bool safe_found = false;
  for (const Vec3& c : candidates) {
    const double mg = std::min(margin(c), wall_margin(c));
    const double change = (c - v_fly).squaredNorm();
    if (mg >= 0.0) {
      if (!safe_found || change < best_change) {
        best = c;
        best_change = change;
        safe_found = true;
      }
    } else if (!safe_found && mg > best_margin) {
      best = c;
      best_margin = mg;
    }
  }
  *braked = true;
  return best;
}

Vec3 CmaPlanner::escape_velocity(Member& m, int agent, const Vec3& x, const GoalView& goal_view,
                                 double t) {
  const bool planar = config_.planar;
  const double r_a = snap_.agents[agent].radius;
  const Vec3 g = goal_direction(x, goal_view);
  // The nearest obstacle surface among those whose fields reach here, else the one followed.
  Eval e;
  int nearest = -1;
  double d_near = std::numeric_limits<double>::infinity();
  const double shell = r_a + guard_shell(config_);
  obstacle_hash_.for_each_at(x, [&](int j) {
    const double d = distance_to_shape(snap_.obstacles[j], x, 1.0, planar);
    // evasion: a moving obstacle makes no lasting trap, so only still ones are followed.
    const bool followable = !config_.evasion || obs_v_[j].squaredNorm() <= kTiny;
    if (followable && d < d_near && d < 2.0 * (config_.allowance + r_a)) {
      d_near = d;
      nearest = j;
    }
    if (d < shell) {  // hard safety shell while following
      const Vec3 n = unit_or_zero(
          flatten(closest_point_on_shape(snap_.obstacles[j], x, 1.0, planar), planar) - x);
      e.add_guard(n, obs_v_[j]);
    }
  });
  if (nearest >= 0) m.wall = nearest;
  Vec3 dir;
  Vec3 n = Vec3::Zero();
  if (m.wall < 0 || static_cast<std::size_t>(m.wall) >= snap_.obstacles.size()) {
    dir = unit_or_zero(g + m.side * right_of(g));  // a stall among vehicles: step aside
  } else {
    const ObstacleState& o = snap_.obstacles[m.wall];
    Vec3 away = x - flatten(closest_point_on_shape(o, x, 1.0, planar), planar);
    away.z() = 0.0;  // follow in the horizontal plane
    if (away.squaredNorm() < kTiny) away = Vec3(x - obs_c_[m.wall]).cwiseProduct(Vec3(1, 1, 0));
    n = unit_or_zero(away);
    m.n_wall = n;
    const double d = away.norm();
    const double standoff = config_.allowance + r_a;
    const double err = std::clamp((standoff - d) / standoff, -1.0, 1.0);
    Vec3 tangent = m.side * right_of(n);
    tangent.z() = 0.0;
    dir = unit_or_zero(tangent) + err * n;
  }
  const double d_goal = goal_distance(x, goal_view);
  const bool free = n.squaredNorm() == 0.0 || g.dot(n) >= 0.0;
  const bool closer = d_goal < m.d_hit - config_.stall_progress;
  if ((closer && free) || (m.wall < 0 && t - m.t_escape >= config_.stall_window)) {
    m.escaping = false;
    m.wall = -1;
    m.stall.reset(t, d_goal);
  } else if (t - m.t_escape >= 15.0 * config_.stall_window) {
    m.side = -m.side;  // this way round takes too long: try the other
    m.t_escape = t;
  }
  const Vec3 sep = config_.weights.separation > 0.0 && config_.allowance > 0.0
                       ? unit_or_zero(separation_sum(agent, x, Vec3::Zero(), g, &e))
                       : Vec3::Zero();
  Vec3 v = unit_or_zero(unit_or_zero(dir) + config_.weights.separation * sep) * config_.vmax;
  if (config_.surface_guard) v = guard(v, e);
  if (planar) v.z() = 0.0;
  return v;
}

void CmaPlanner::plan(const Snapshot& snapshot, const CommunityTask& task, double dt,
                      std::span<PlanOutput> out) {
  const std::size_t count = std::min(task.members.size(), out.size());
  if (members_.size() < count) {
    members_.resize(count);  // more members than announced: grows once
    for (Member& m : members_) m.stall.configure(config_.stall_window, config_.stall_progress);
  }
  snap_ = snapshot;
  dt_ = dt > 0.0 && std::isfinite(dt) ? dt : 1.0 / config_.rate;
  prepare(snapshot, task);
  const bool planar = config_.planar;
  slot_agent_.resize(count);
  goal_.resize(count);
  const int k = config_.bezier_order;
  const double vmax = config_.vmax;

  for (std::size_t i = 0; i < count; ++i) {
    PlanOutput& o = out[i];
    Member& m = members_[i];
    const int a = task.members[i];
    slot_agent_[i] = a;
    const bool valid_goal = i < task.goals_W.size() && task.goals_W[i].allFinite();
    goal_[i] = valid_goal ? flatten(task.goals_W[i], planar) : Vec3::Zero();
    if (a < 0 || static_cast<std::size_t>(a) >= snapshot.agents.size() || !valid_goal ||
        !p_[a].allFinite() || !v_[a].allFinite()) {
      o.v_setpoint_W.setZero();  // bad input: hold
      o.status = PlanStatus::Stalled;
      continue;
    }
    const Vec3& x = p_[a];
    const Vec3& goal = goal_[i];
    const GoalView gv{goal, i < fields_.size() ? fields_[i] : nullptr};
    const double d_goal = (goal - x).norm();
    // Progress, for stall detection: along the geodesic where there is one.
    const double d_path = gv.field != nullptr ? goal_distance(x, gv) : d_goal;
    const double t = snapshot.t;

    Vec3 v;
    PlanStatus status = PlanStatus::Moving;
    if (m.escaping) {
      v = escape_velocity(m, a, x, gv, t);
      status = m.escaping ? PlanStatus::Escaping : PlanStatus::Moving;
      m.curve_valid = false;
      if (m.escaping && config_.braking && config_.evasion) {
        // Boundary following knows only the followed surface: brake for moving threats too.
        Eval eval;
        obstacle_sum(a, x, gv, Vec3::Zero(), goal_direction(x, gv), &eval);
        bool braked = false;
        v = apply_braking(a, x, v, eval, &braked);
        if (braked) status = PlanStatus::Braking;
      }
    }
    if (!m.escaping) {
      Eval eval;
      if (k >= 2) {
        const bool feedforward = config_.bezier_tracking == BezierTracking::Feedforward;
        if (!m.curve_valid || m.curve_step >= k) {
          // Chord: the vehicle must be within one step of the curve's end to chain. Feed-forward
          // flies the curve's own velocity, so the curve chains while the vehicle is within an
          // allowance of it (the correction pulls it back); farther, it restarts at the vehicle.
          const double drift = feedforward ? std::max(config_.allowance, vmax * dt_) : vmax * dt_;
          const bool chain = m.curve_valid && (x - m.ctrl[k]).norm() <= drift;
          m.ctrl[0] = chain ? m.ctrl[k] : x;
          Vec3 xp = m.ctrl[0], vp = m.v_prev;
          for (int s = 1; s <= k; ++s) {
            vp = rule(a, xp, vp, vp, gv, nullptr);
            xp += vp * dt_;
            m.ctrl[s] = xp;
          }
          m.curve_step = 0;
          m.curve_valid = true;
        }
        Vec3 here = Vec3::Zero();  // the curve point the vehicle should be at now
        for (int s = 0; s <= k; ++s) here += bern_[m.curve_step][s] * m.ctrl[s];
        ++m.curve_step;
        Vec3 target = Vec3::Zero();
        for (int s = 0; s <= k; ++s) target += bern_[m.curve_step][s] * m.ctrl[s];
        if (feedforward) {
          // The curve's velocity over this tick, plus a correction toward the curve whose gain
          // sits well below the velocity loop's bandwidth, bounded to 0.3 vmax.
          const Vec3 correction = limit(config_.track_gain * (here - x), 0.3 * vmax);
          v = limit((target - here) / dt_ + correction, vmax);
        } else {
          v = limit((target - x) / dt_, vmax);
        }
        if (config_.braking || config_.surface_guard) {
          const Vec3 g = goal_direction(x, gv);
          obstacle_sum(a, x, gv, Vec3::Zero(), g, &eval);
          if (config_.surface_guard && config_.allowance > 0.0 && config_.weights.separation > 0.0)
            separation_sum(a, x, Vec3::Zero(), g, &eval);
        }
      } else {
        v = rule(a, x, v_[a], m.v_prev, gv,
                 config_.braking || config_.surface_guard ? &eval : nullptr);
      }
      if (config_.surface_guard) v = guard(v, eval);
      if (config_.arrival && !eval.in_field)
        v = limit(v, vmax * std::min(1.0, d_goal / config_.braking_distance));
      if (config_.max_accel > 0.0) {
        // Slew limit: what the vehicle can follow. The guard still has the last word.
        v = m.v_prev + limit(v - m.v_prev, config_.max_accel * dt_);
        if (config_.surface_guard) v = guard(v, eval);
      }
      if (config_.braking) {
        bool braked = false;
        v = apply_braking(a, x, v, eval, &braked);
        if (braked) {
          status = PlanStatus::Braking;
          m.curve_valid = false;  // the curve no longer starts where we will be
        }
      }
    }
    if (planar) v.z() = 0.0;
    if (!v.allFinite()) v.setZero();
    v = limit(v, vmax);

    // Stall detection (paused while braking on purpose) and the escape trigger.
    if (d_goal <= task.tolerance) {
      status = PlanStatus::Arrived;
      m.stall.reset(t, d_path);
      m.escaping = false;
    } else if (status != PlanStatus::Braking && !m.escaping) {
      if (m.stall.update(t, d_path)) {
        status = PlanStatus::Stalled;
        if (config_.stall_escape) {
          m.escaping = true;
          m.d_hit = d_path;
          m.t_escape = t;
          m.n_wall.setZero();
          m.wall = -1;
          m.side = 1.0;
          m.stall.reset(t, d_path);
        }
      }
    }
    m.v_prev = v;
    o.v_setpoint_W = v;
    o.status = status;
  }
}

}  // namespace cmasim::planner
