#include "cmasim/stress/invariants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cmasim/engine/simulation.hpp"

namespace cmasim::stress {

std::string_view to_string(Invariant kind) {
  switch (kind) {
    case Invariant::NonFinite:
      return "non_finite";
    case Invariant::OutsideArena:
      return "outside_arena";
    case Invariant::Interpenetration:
      return "interpenetration";
    case Invariant::Energy:
      return "energy";
    case Invariant::Momentum:
      return "momentum";
    case Invariant::Setpoint:
      return "setpoint";
    case Invariant::RotorSpeed:
      return "rotor_speed";
    case Invariant::Asleep:
      return "asleep";
    case Invariant::Crash:
      return "crash";
    case Invariant::Timeout:
      return "timeout";
    case Invariant::Nondeterminism:
      return "nondeterminism";
  }
  return "?";
}

namespace {

std::string format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string where(const SourceLoc& loc) {
  return loc.file + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.column);
}

}  // namespace

InvariantChecker::InvariantChecker(const InvariantLimits& limits) : limits_(limits) {}

bool InvariantChecker::conserves_obstacle_energy(const WorldSpec& spec) {
  return spec.drones.empty() && std::none_of(spec.obstacles.begin(), spec.obstacles.end(),
                                             [](const ObstacleSpec& o) { return o.gravity; });
}

std::string InvariantChecker::describe_body(const WorldSpec& spec, int body) const {
  const int n_drones = static_cast<int>(spec.drones.size());
  if (body < 0) return "the arena";
  if (body < n_drones) {
    const DroneSpec& d = spec.drones[body];
    return "drone " + std::to_string(body) + " (community '" + spec.communities[d.community].name +
           "', " + where(d.loc) + ")";
  }
  const int i = body - n_drones;
  const ObstacleSpec& o = spec.obstacles[i];
  return "obstacle " + std::to_string(i) + " (" + std::string(shape_name(o.shape)) + ", " +
         where(o.loc) + (o.from_random ? ", random block" : "") + ")";
}

double InvariantChecker::smallest_half_extent(const WorldSpec& spec, int body) const {
  const int n_drones = static_cast<int>(spec.drones.size());
  if (body < n_drones) {
    const VehicleModel& m = spec.models[spec.drones[body].model];
    switch (m.collision) {
      case CollisionKind::Sphere:
        return m.collision_radius;
      case CollisionKind::Cylinder:
        return std::min(m.collision_radius, 0.5 * m.collision_height);
      case CollisionKind::Box:
        return 0.5 * m.collision_size.minCoeff();
    }
  }
  return spec.obstacles[body - n_drones].geometry.smallest_half_extent;
}

void InvariantChecker::on_start(const Simulation& sim) {
  const WorldSpec& spec = sim.spec();
  const int n_drones = static_cast<int>(spec.drones.size());
  const int n_bodies = n_drones + static_cast<int>(spec.obstacles.size());
  depth_.assign(n_bodies, BodyPenetration{});
  overlap_ticks_.assign(n_bodies, 0);
  outside_ticks_.assign(n_bodies, 0);
  half_extent_.resize(n_bodies);
  for (int b = 0; b < n_bodies; ++b) half_extent_[b] = smallest_half_extent(spec, b);
  vmax_.resize(n_drones);
  for (int i = 0; i < n_drones; ++i)
    vmax_[i] = spec.communities[spec.drones[i].community].planner.vmax;

  conservative_ = conserves_obstacle_energy(spec);
  energy0_ = sim.obstacle_kinetic_energy();
  momentum_expected_ = sim.obstacle_momentum();
  momentum_scale_ = 0.0;
  for (std::size_t i = 0; i < spec.obstacles.size(); ++i)
    momentum_scale_ += spec.obstacles[i].mass * sim.state().obstacles[i].v_WO_W.norm();
}

void InvariantChecker::add(Violation v) {
  // Only the first of each kind keeps its details.
  if (counts_[static_cast<int>(v.kind)]++ == 0) first_.push_back(std::move(v));
  ++total_;
}

void InvariantChecker::record(Invariant kind, const Simulation& sim, std::string body, double value,
                              double limit, const std::string& what) {
  if (counts_[static_cast<int>(kind)] > 0) {  // details known: count only, no allocation
    ++counts_[static_cast<int>(kind)];
    ++total_;
    return;
  }
  const SimState& s = sim.state();
  Violation v;
  v.kind = kind;
  v.tick = s.tick;
  v.t = s.t;
  v.body = std::move(body);
  v.value = value;
  v.limit = limit;
  v.message = std::string(to_string(kind)) + ": " + v.body + " " + what + " at tick " +
              std::to_string(s.tick) + " (t = " + format(s.t) + " s): " + format(value) +
              " against a limit of " + format(limit);
  add(std::move(v));
}

void InvariantChecker::check_outside(const Simulation& sim, int body, double inside,
                                     std::int64_t max_ticks) {
  // A centre beyond a wall's inner face is a deep overlap with the wall; it is tunnelling once
  // the body stays out longer than any overlap may last (an escaped body never comes back).
  margins_.max_outside = std::max(margins_.max_outside, -inside);
  if (inside >= 0.0) {
    outside_ticks_[body] = 0;
    return;
  }
  if (++outside_ticks_[body] == max_ticks + 1)
    record(Invariant::OutsideArena, sim, describe_body(sim.spec(), body), -inside, 0.0,
           "has been outside the arena for more than " + format(limits_.max_overlap_time) +
               " s, by [m]");
}

void InvariantChecker::on_step(const Simulation& sim) {
  const WorldSpec& spec = sim.spec();
  const SimState& s = sim.state();
  const int n_drones = static_cast<int>(s.drones.size());
  const int n_obstacles = static_cast<int>(s.obstacles.size());
  const double h = 1.0 / spec.physics.rate_hz;
  const Vec3& size = spec.arena.size;
  const auto max_ticks = static_cast<std::int64_t>(std::ceil(limits_.max_overlap_time / h));

  // Finite state, and every centre inside the arena.
  for (int i = 0; i < n_drones; ++i) {
    const DroneState& d = s.drones[i];
    if (!d.p_WB.allFinite() || !d.v_WB_W.allFinite() || !d.w_WB_B.allFinite() ||
        !d.q_WB.coeffs().allFinite()) {
      record(Invariant::NonFinite, sim, describe_body(spec, i), NAN, 0.0, "has a non-finite state");
    } else {
      check_outside(sim, i, std::min(d.p_WB.minCoeff(), (size - d.p_WB).minCoeff()), max_ticks);
    }
  }
  for (int i = 0; i < n_obstacles; ++i) {
    const ObstacleState& o = s.obstacles[i];
    if (!o.p_WO.allFinite() || !o.v_WO_W.allFinite() || !o.w_WO_W.allFinite() ||
        !o.q_WO.coeffs().allFinite()) {
      record(Invariant::NonFinite, sim, describe_body(spec, n_drones + i), NAN, 0.0,
             "has a non-finite state");
    } else {
      check_outside(sim, n_drones + i, std::min(o.p_WO.minCoeff(), (size - o.p_WO).minCoeff()),
                    max_ticks);
    }
  }

  // Sustained interpenetration: the limit scales with the smaller of the two bodies.
  sim.penetrations(depth_);
  for (std::size_t b = 0; b < depth_.size(); ++b) {
    const BodyPenetration& p = depth_[b];
    margins_.max_depth = std::max(margins_.max_depth, p.depth);
    double extent = half_extent_[b];
    if (p.other >= 0) extent = std::min(extent, half_extent_[p.other]);
    const double limit = std::max(limits_.min_depth, limits_.depth_fraction * extent);
    if (p.depth <= limit) {
      overlap_ticks_[b] = 0;
      continue;
    }
    if (++overlap_ticks_[b] == max_ticks + 1) {
      record(Invariant::Interpenetration, sim,
             describe_body(spec, static_cast<int>(b)) + " and " + describe_body(spec, p.other),
             p.depth, limit,
             "have overlapped for more than " + format(limits_.max_overlap_time) + " s by [m]");
    }
  }

  // Energy and momentum, where they have closed forms. Momentum changes only by what the
  // static bodies (walls, static obstacles) push.
  if (conservative_ && n_obstacles > 0) {
    const double e = sim.obstacle_kinetic_energy();
    const double drift = energy0_ > 0.0 ? std::abs(e - energy0_) / energy0_ : std::abs(e);
    margins_.max_energy_drift = std::max(margins_.max_energy_drift, drift);
    if (drift > limits_.energy_tolerance)
      record(Invariant::Energy, sim, "the obstacles", drift, limits_.energy_tolerance,
             "lost or gained kinetic energy (relative)");
    const Vec3 j = sim.static_impulse_on_obstacles();
    momentum_expected_ += j;
    momentum_scale_ += j.norm();
    const double residual =
        (sim.obstacle_momentum() - momentum_expected_).norm() / std::max(momentum_scale_, 1e-300);
    margins_.max_momentum_residual = std::max(margins_.max_momentum_residual, residual);
    if (residual > limits_.momentum_tolerance)
      record(Invariant::Momentum, sim, "the obstacles", residual, limits_.momentum_tolerance,
             "changed momentum beyond the static bodies' impulse (relative)");
  }

  // Planner setpoints and rotor speeds.
  for (int i = 0; i < n_drones; ++i) {
    const DroneState& d = s.drones[i];
    const double speed = d.v_setpoint_W.norm();
    const double ratio = vmax_[i] > 0.0 ? speed / vmax_[i] : speed;
    margins_.max_setpoint_ratio = std::max(margins_.max_setpoint_ratio, ratio);
    if (!std::isfinite(speed) || ratio > 1.0 + limits_.setpoint_slack)
      record(Invariant::Setpoint, sim, describe_body(spec, i), speed, vmax_[i],
             "has a setpoint speed [m/s] above vmax");
    const VehicleModel& m = spec.models[spec.drones[i].model];
    for (std::size_t r = 0; r < m.rotors.size(); ++r) {
      const double lo = std::min(d.rotor_rpm[r], d.rotor_cmd_rpm[r]);
      const double hi = std::max(d.rotor_rpm[r], d.rotor_cmd_rpm[r]);
      if (!(lo >= 0.0) || !(hi <= m.max_rpm)) {
        record(Invariant::RotorSpeed, sim, describe_body(spec, i), lo < 0.0 ? lo : hi, m.max_rpm,
               "has a rotor speed [rpm] outside [0, max_rpm]");
        break;
      }
    }
  }

  if (sim.any_body_asleep())
    record(Invariant::Asleep, sim, "a body", 1.0, 0.0, "was put to sleep by Bullet");
}

}  // namespace cmasim::stress
