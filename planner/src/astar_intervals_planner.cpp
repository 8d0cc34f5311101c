#include "cmasim/planner/astar_intervals_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cmasim/planner/obstacle_geometry.hpp"

namespace cmasim::planner {

AStarIntervalsPlanner::AStarIntervalsPlanner(const PlannerConfig& config, int member_count)
    : config_(config) {
  members_.resize(static_cast<std::size_t>(std::max(0, member_count)));
}

void AStarIntervalsPlanner::reserve(const ArenaBounds& arena) {
  arena_ = arena;
  const Vec3 size = (arena.max_W - arena.min_W).cwiseMax(0.0);
  double cell = config_.cell;
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1.0;
  for (int attempt = 0; attempt < 64; ++attempt) {
    double cells = 1.0;
    for (int k = 0; k < 3; ++k) {
      n_[k] =
          (config_.planar && k == 2) ? 1 : std::max(1, static_cast<int>(std::ceil(size[k] / cell)));
      cells *= n_[k];
    }
    if (cells <= static_cast<double>(kMaxCells)) break;
    cell *= 1.25;
  }
  cell_ = cell;
  const std::size_t cells = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  blocked_.assign(cells, 0);
  g_.assign(cells, 0.0f);
  f_.assign(cells, 0.0f);
  parent_.assign(cells, -1);
  heap_pos_.assign(cells, -1);
  heap_.assign(cells, 0);
  stamp_.assign(cells, 0);
  trace_.reserve(cells);
  const std::size_t path_reserve = static_cast<std::size_t>(4 * (n_[0] + n_[1] + n_[2]));
  for (Member& m : members_) m.path.reserve(path_reserve);
  sized_ = true;
}

int AStarIntervalsPlanner::cell_of(const Vec3& p) const {
  int c[3];
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor((p[k] - arena_.min_W[k]) / cell_);
    c[k] = !(f >= 0.0) ? 0 : (f >= n_[k] - 1 ? n_[k] - 1 : static_cast<int>(f));
  }
  return (c[2] * n_[1] + c[1]) * n_[0] + c[0];
}

Vec3 AStarIntervalsPlanner::centre_of(int c) const {
  const int x = c % n_[0], y = (c / n_[0]) % n_[1], z = c / (n_[0] * n_[1]);
  Vec3 p = arena_.min_W + cell_ * Vec3(x + 0.5, y + 0.5, z + 0.5);
  if (config_.planar) p.z() = 0.0;
  return p;
}

void AStarIntervalsPlanner::mark_blocked(const Snapshot& s, double body_radius) {
  std::fill(blocked_.begin(), blocked_.end(), 0);
  const bool planar = config_.planar;
  // Conservative: a cell is blocked when any part of it is within the body radius of a shape.
  const double radius = body_radius + 0.5 * cell_ * std::sqrt(planar ? 2.0 : 3.0);
  for (const ObstacleState& o : s.obstacles) {
    if (!o.p_W.allFinite()) continue;
    const double reach = o.bounding_radius + radius;
    const Vec3 lo = o.p_W - Vec3::Constant(reach), hi = o.p_W + Vec3::Constant(reach);
    int a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] =
          std::clamp(static_cast<int>(std::floor((lo[k] - arena_.min_W[k]) / cell_)), 0, n_[k] - 1);
      b[k] =
          std::clamp(static_cast<int>(std::floor((hi[k] - arena_.min_W[k]) / cell_)), 0, n_[k] - 1);
    }
    if (planar) a[2] = b[2] = 0;
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x) {
          const int c = (z * n_[1] + y) * n_[0] + x;
          if (!blocked_[c] && distance_to_shape(o, centre_of(c), 1.0, planar) <= radius)
            blocked_[c] = 1;
        }
  }
}

void AStarIntervalsPlanner::heap_up(int i) {
  const int c = heap_[i];
  while (i > 0) {
    const int parent = (i - 1) / 2;
    if (f_[heap_[parent]] <= f_[c]) break;
    heap_[i] = heap_[parent];
    heap_pos_[heap_[i]] = i;
    i = parent;
  }
  heap_[i] = c;
  heap_pos_[c] = i;
}

void AStarIntervalsPlanner::heap_down(int i) {
  const int n = static_cast<int>(heap_size_);
  const int c = heap_[i];
  for (;;) {
    int child = 2 * i + 1;
    if (child >= n) break;
    if (child + 1 < n && f_[heap_[child + 1]] < f_[heap_[child]]) ++child;
    if (f_[c] <= f_[heap_[child]]) break;
    heap_[i] = heap_[child];
    heap_pos_[heap_[i]] = i;
    i = child;
  }
  heap_[i] = c;
  heap_pos_[c] = i;
}

void AStarIntervalsPlanner::heap_push(int c) {
  heap_[heap_size_] = c;
  heap_up(static_cast<int>(heap_size_++));
}

int AStarIntervalsPlanner::heap_pop() {
  const int top = heap_[0];
  heap_pos_[top] = -2;  // closed
  if (--heap_size_ > 0) {
    heap_[0] = heap_[heap_size_];
    heap_down(0);
  }
  return top;
}

bool AStarIntervalsPlanner::search(int start, int goal, std::vector<Vec3>& path,
                                   const Vec3& start_W, const Vec3& goal_W) {
  if (++generation_ == 0) {  // wrapped: forget every stamp
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  // The exact free-space cost of a 26- (8-) connected grid path: the octile distance, in cells.
  const int gx = goal % n_[0], gy = (goal / n_[0]) % n_[1], gz = goal / (n_[0] * n_[1]);
  const double k3 = std::sqrt(3.0) - std::sqrt(2.0), k2 = std::sqrt(2.0) - 1.0;
  auto h = [&](int c) {
    int d[3] = {std::abs(c % n_[0] - gx), std::abs((c / n_[0]) % n_[1] - gy),
                std::abs(c / (n_[0] * n_[1]) - gz)};
    std::sort(d, d + 3);
    // Slightly inflated (1e-6) so that ties go to the deeper node; paths stay within 1e-6 of
    // the optimum.
    return static_cast<float>(cell_ * (k3 * d[0] + k2 * d[1] + d[2]) * (1.0 + 1e-6));
  };
  auto touch = [&](int c) {
    if (stamp_[c] != generation_) {
      stamp_[c] = generation_;
      g_[c] = std::numeric_limits<float>::infinity();
      parent_[c] = -1;
      heap_pos_[c] = -1;
    }
  };
  heap_size_ = 0;
  touch(start);
  g_[start] = 0.0f;
  f_[start] = h(start);
  heap_push(start);
  const int zr = config_.planar ? 0 : 1;
  bool found = false;
  while (heap_size_ > 0) {
    const int c = heap_pop();
    if (c == goal) {
      found = true;
      break;
    }
    const int cx = c % n_[0], cy = (c / n_[0]) % n_[1], cz = c / (n_[0] * n_[1]);
    for (int dz = -zr; dz <= zr; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int x = cx + dx, y = cy + dy, z = cz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= n_[0] || y >= n_[1] || z >= n_[2]) continue;
          const int nb = (z * n_[1] + y) * n_[0] + x;
          if (blocked_[nb] && nb != goal) continue;
          touch(nb);
          if (heap_pos_[nb] == -2) continue;
          const float step = static_cast<float>(
              cell_ * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)));
          const float g = g_[c] + step;
          if (g < g_[nb]) {
            g_[nb] = g;
            f_[nb] = g + h(nb);
            parent_[nb] = c;
            if (heap_pos_[nb] >= 0)
              heap_up(heap_pos_[nb]);
            else
              heap_push(nb);
          }
        }
  }
  path.clear();
  if (!found) return false;
  trace_.clear();
  for (int c = goal; c != -1; c = parent_[c]) trace_.push_back(c);
  // World points from start to goal; the cell centres of start and goal become the exact points.
  path.push_back(start_W);
  for (std::size_t i = trace_.size(); i-- > 0;) {
    if (i == trace_.size() - 1 || i == 0) continue;
    path.push_back(centre_of(trace_[i]));
  }
  path.push_back(goal_W);
  return true;
}

void AStarIntervalsPlanner::plan(const Snapshot& snapshot, const CommunityTask& task, double dt,
                                 std::span<PlanOutput> out) {
  const std::size_t count = std::min(task.members.size(), out.size());
  if (members_.size() < count) members_.resize(count);
  const ArenaBounds& arena = snapshot.arena;
  if (!sized_ || arena.min_W != arena_.min_W || arena.max_W != arena_.max_W) reserve(arena);
  const bool planar = config_.planar;
  bool blocked_ready = false;
  double radius = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const int a = task.members[i];
    if (a >= 0 && static_cast<std::size_t>(a) < snapshot.agents.size())
      radius = std::max(radius, snapshot.agents[a].radius);
  }
  for (std::size_t i = 0; i < count; ++i) {
    PlanOutput& o = out[i];
    Member& m = members_[i];
    const int a = task.members[i];
    if (a < 0 || static_cast<std::size_t>(a) >= snapshot.agents.size() ||
        i >= task.goals_W.size() || !task.goals_W[i].allFinite() ||
        !snapshot.agents[a].p_W.allFinite()) {
      o.v_setpoint_W.setZero();
      o.status = PlanStatus::Stalled;
      continue;
    }
    const Vec3 x = flatten(snapshot.agents[a].p_W, planar);
    const Vec3 goal = flatten(task.goals_W[i], planar);
    const double d_goal = (goal - x).norm();
    if (!m.planned || snapshot.t - m.t_plan >= config_.replan - 1e-9 || goal != m.goal) {
      if (!blocked_ready) {
        mark_blocked(snapshot, radius);
        blocked_ready = true;
      }
      m.found = search(cell_of(x), cell_of(goal), m.path, x, goal);
      m.next = 1;
      m.planned = true;
      m.t_plan = snapshot.t;
      m.goal = goal;
    }
    if (!m.found) {
      o.v_setpoint_W.setZero();
      o.status = d_goal <= task.tolerance ? PlanStatus::Arrived : PlanStatus::Stalled;
      continue;
    }
    // Pursue the point one step ahead along the path (by arc length): the vehicle flies the
    // polyline of cell centres, cutting each corner by less than one step.
    const double speed = config_.vmax * std::min(1.0, d_goal / config_.braking_distance);
    const double step = speed * std::max(dt, 1e-9);
    double remaining = step;
    Vec3 from = x, target = m.path.back();
    while (m.next < m.path.size()) {
      const Vec3 seg = m.path[m.next] - from;
      const double len = seg.norm();
      if (len >= remaining) {
        target = from + seg * (remaining / len);
        break;
      }
      remaining -= len;
      from = m.path[m.next];
      target = from;
      ++m.next;
    }
    Vec3 v = (target - x) / std::max(dt, 1e-9);
    if (planar) v.z() = 0.0;
    o.v_setpoint_W = v.allFinite() ? v : Vec3::Zero();
    o.status = d_goal <= task.tolerance ? PlanStatus::Arrived : PlanStatus::Moving;
  }
}

}  // namespace cmasim::planner
