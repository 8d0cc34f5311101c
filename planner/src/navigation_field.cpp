#include <algorithm>
#include <cmath>
#include <limits>

#include "cmasim/planner/guidance.hpp"

namespace cmasim::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Heap order: least f first, ties by cell index, so that the search is the same everywhere.
bool later(const auto& a, const auto& b) {
  return a.f > b.f || (a.f == b.f && a.index > b.index);
}

}  // namespace

FieldStatus NavigationField::reset(const GuidanceGrid* grid, const Vec3& goal_W) {
  grid_ = grid;
  goal_W_ = goal_W;
  focused_ = false;
  settled_count_ = 0;
  const std::size_t n = static_cast<std::size_t>(grid->size());
  g_.assign(n, kInf);
  parent_.assign(n, -1);
  state_.assign(n, kNew);
  heap_.clear();
  goal_cell_ = grid->cell_of(goal_W);
  if (goal_cell_ < 0) return FieldStatus::GoalOutside;
  if (grid->hard(goal_cell_)) return FieldStatus::GoalBlocked;
  g_[static_cast<std::size_t>(goal_cell_)] = 0.0;
  parent_[static_cast<std::size_t>(goal_cell_)] = static_cast<std::int32_t>(goal_cell_);
  push(goal_cell_);
  if (grid->blocked(goal_cell_)) seed_soft_goal();
  return FieldStatus::Ready;
}

void NavigationField::seed_soft_goal() {
  // The goal is nearer static geometry than the margin: every cell within the margin's reach of
  // it that the goal sees past the hard cells hangs straight off the goal, soft or free.
  const GuidanceGrid& G = *grid_;
  const int reach = static_cast<int>(std::ceil(G.inflate() / G.cell())) + 1;
  const double within = G.inflate() + 1.5 * G.cell();
  int gx, gy, gz;
  G.coords(goal_cell_, &gx, &gy, &gz);
  const int zr = G.planar() ? 0 : reach;
  for (int z = gz - zr; z <= gz + zr; ++z)
    for (int y = gy - reach; y <= gy + reach; ++y)
      for (int x = gx - reach; x <= gx + reach; ++x) {
        if (!G.inside(x, y, z)) continue;
        const std::int64_t i = G.index(x, y, z);
        if (i == goal_cell_ || G.hard(i)) continue;
        const Vec3 c = G.centre_W(i);
        const double d = (position(goal_cell_) - c).norm();
        if (d > within || !G.line_of_sight(goal_W_, c, true)) continue;
        g_[static_cast<std::size_t>(i)] = d;
        parent_[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(goal_cell_);
        push(i);
        state_[static_cast<std::size_t>(i)] = kSeed;
      }
}

void NavigationField::focus_on(const Vec3& start_W) {
  focused_ = true;
  focus_W_ = start_W;
  // Re-key what is queued (only the goal, unless the search has already run).
  for (Entry& e : heap_) e.f = g_[static_cast<std::size_t>(e.index)] + heuristic(e.index);
  std::make_heap(heap_.begin(), heap_.end(),
                 [](const Entry& a, const Entry& b) { return later(a, b); });
}

double NavigationField::heuristic(std::int64_t i) const {
  if (!focused_) return 0.0;
  Vec3 d = grid_->centre_W(i) - focus_W_;
  if (grid_->planar()) d.z() = 0.0;
  return d.norm();
}

void NavigationField::push(std::int64_t i) {
  state_[static_cast<std::size_t>(i)] = kOpen;
  heap_.push_back({g_[static_cast<std::size_t>(i)] + heuristic(i), i});
  std::push_heap(heap_.begin(), heap_.end(),
                 [](const Entry& a, const Entry& b) { return later(a, b); });
}

Vec3 NavigationField::position(std::int64_t i) const {
  if (i == goal_cell_)
    return grid_->planar() ? Vec3(goal_W_.x(), goal_W_.y(), grid_->centre_W(i).z()) : goal_W_;
  return grid_->centre_W(i);
}

double NavigationField::step_length(std::int64_t a, std::int64_t b) const {
  return (position(a) - position(b)).norm();
}

void NavigationField::expand_one() {
  const GuidanceGrid& G = *grid_;
  const auto cmp = [](const Entry& a, const Entry& b) { return later(a, b); };
  std::pop_heap(heap_.begin(), heap_.end(), cmp);
  const std::int64_t s = heap_.back().index;
  heap_.pop_back();
  const std::size_t su = static_cast<std::size_t>(s);
  if (state_[su] == kClosed) return;
  int sx, sy, sz;
  G.coords(s, &sx, &sy, &sz);
  // The search's grid steps: 8 neighbours in the plane (a diagonal one only where both cells
  // beside it are free, so it never cuts a blocked corner), the 6 face neighbours in 3D. Parents
  // make the paths any-angle; the steps only order the search.
  const bool planar = G.planar();
  const int count = planar ? 8 : 6;
  static constexpr int kPlanar[8][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},  {0, -1, 0},
                                        {1, 1, 0}, {1, -1, 0}, {-1, 1, 0}, {-1, -1, 0}};
  static constexpr int kFaces[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                       {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  // Soft cells (nearer static geometry than the margin, but clear of the bounding radius) are
  // crossed at kSoftCost times their length, by grid steps only (no line of sight passes them):
  // a gap too narrow for the margin is a costly way through, not a wall.
  const auto hard = [&](int x, int y, int z) {
    return !G.inside(x, y, z) || G.hard(G.index(x, y, z));
  };
  const auto neighbour = [&](int k, std::int64_t* n) {
    const int* d = planar ? kPlanar[k] : kFaces[k];
    const int x = sx + d[0], y = sy + d[1], z = sz + d[2];
    if (hard(x, y, z)) return false;
    if (d[0] != 0 && d[1] != 0 && (hard(sx + d[0], sy, sz) || hard(sx, sy + d[1], sz)))
      return false;
    *n = G.index(x, y, z);
    return true;
  };
  const double soft_s = G.blocked(s) ? kSoftCost : 1.0;
  // Lazy Theta*: s was queued through its parent's line of sight, unchecked. Check it now; if it
  // fails, s hangs off its best settled neighbour instead.
  const std::int64_t p = parent_[su];
  if (p != s && state_[su] != kSeed && !G.line_of_sight(position(s), position(p))) {
    double best = kInf;
    std::int64_t best_parent = -1;
    for (int k = 0; k < count; ++k) {
      // Any settled neighbour will do, a soft-blocked one by the goal too (it is in the tree).
      const int* d = planar ? kPlanar[k] : kFaces[k];
      const int x = sx + d[0], y = sy + d[1], z = sz + d[2];
      if (!G.inside(x, y, z)) continue;
      const std::int64_t n = G.index(x, y, z);
      if (state_[static_cast<std::size_t>(n)] != kClosed) continue;
      if (d[0] != 0 && d[1] != 0 &&
          (G.hard(G.index(sx + d[0], sy, sz)) || G.hard(G.index(sx, sy + d[1], sz))))
        continue;
      const double c = g_[static_cast<std::size_t>(n)] + soft_s * step_length(n, s);
      if (c < best) {
        best = c;
        best_parent = n;
      }
    }
    if (best_parent < 0) return;  // cannot happen: s was queued from a settled neighbour
    g_[su] = best;
    parent_[su] = static_cast<std::int32_t>(best_parent);
  }
  state_[su] = kClosed;
  ++settled_count_;
  const std::int64_t ps = parent_[su];
  const Vec3 p_ps = position(ps);
  const Vec3 p_s = G.centre_W(s);
  for (int k = 0; k < count; ++k) {
    std::int64_t n;
    if (!neighbour(k, &n)) continue;
    const std::size_t nu = static_cast<std::size_t>(n);
    if (state_[nu] == kClosed) continue;
    const int* d = planar ? kPlanar[k] : kFaces[k];
    // Through s's parent, assuming the line of sight (checked when n is settled), while that
    // parent is near enough for the check to stay cheap. Past that reach, through a relay: the
    // cell on the segment from n to that parent, kParentReach - 1 cells from n, settled already
    // (it is nearer the goal along a line of sight), so that n's chain keeps the segment's
    // direction instead of turning to a grid axis. Else through s itself.
    const Vec3 p_n = p_s + G.cell() * Vec3(d[0], d[1], d[2]);
    const double len = (p_ps - p_n).norm();
    const double hop = (kParentReach - 1.0) * G.cell();
    std::int64_t from = ps;
    double c = g_[static_cast<std::size_t>(ps)] + len;
    if (G.blocked(n)) {  // soft: one grid step from s, at its cost
      from = s;
      c = g_[su] +
          kSoftCost * G.cell() * std::sqrt(double(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    } else if (len > kParentReach * G.cell()) {
      const std::int64_t q = G.cell_of(p_n + (p_ps - p_n) * (hop / len));
      from = q >= 0 && q != n && settled(q) ? q : s;
      c = g_[static_cast<std::size_t>(from)] + (position(from) - p_n).norm();
    }
    if (c < g_[nu]) {
      g_[nu] = c;
      parent_[nu] = static_cast<std::int32_t>(from);
      push(n);
    }
  }
}

void NavigationField::settle_all() {
  while (!heap_.empty()) expand_one();
  heap_.shrink_to_fit();
}

bool NavigationField::settle(std::int64_t i) {
  if (i < 0 || i >= grid_->size()) return false;
  while (state_[static_cast<std::size_t>(i)] != kClosed && !heap_.empty()) expand_one();
  return state_[static_cast<std::size_t>(i)] == kClosed;
}

double NavigationField::distance(std::int64_t i) const {
  return i >= 0 && settled(i) ? g_[static_cast<std::size_t>(i)] : kInf;
}

std::int64_t NavigationField::query_cell(const Vec3& p_W) const {
  const GuidanceGrid& G = *grid_;
  const std::int64_t c = G.cell_of(p_W);
  if (c >= 0 && settled(c) && !G.blocked(c)) return c;
  // Soft, blocked, unsettled or just outside: the settled neighbour that leaves the least to
  // go, a free one if there is one. A soft cell's distance carries the soft cost, so a vehicle
  // that strays a little into a grown layer keeps its free neighbours' path and progress; only
  // deep in a narrow way do the soft cells lead.
  const Vec3 u = (p_W - G.centre_W(0)) / G.cell();
  const int cx = static_cast<int>(std::lround(std::clamp(u.x(), -1.0, G.nx() + 0.0)));
  const int cy = static_cast<int>(std::lround(std::clamp(u.y(), -1.0, G.ny() + 0.0)));
  const int cz =
      G.planar() ? 0 : static_cast<int>(std::lround(std::clamp(u.z(), -1.0, G.nz() + 0.0)));
  const int zr = G.planar() ? 0 : 1;
  double best = kInf;
  std::int64_t best_cell = -1;
  for (int pass = 0; pass < 2 && best_cell < 0; ++pass) {
    if (pass == 1 && c >= 0 && settled(c)) return c;
    for (int dz = -zr; dz <= zr; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!G.inside(cx + dx, cy + dy, cz + dz)) continue;
          const std::int64_t n = G.index(cx + dx, cy + dy, cz + dz);
          if (!settled(n) || (pass == 0 && G.blocked(n))) continue;
          Vec3 d = G.centre_W(n) - p_W;
          if (G.planar()) d.z() = 0.0;
          const double cost = g_[static_cast<std::size_t>(n)] + d.norm();
          if (cost < best) {
            best = cost;
            best_cell = n;
          }
        }
  }
  if (best_cell >= 0) return best_cell;
  // Deeper in a soft-blocked layer (nearer static geometry than the margin, as a start may be):
  // the settled cell within the margin's reach that p_W sees past the hard cells.
  const int reach = static_cast<int>(std::ceil(G.inflate() / G.cell())) + 1;
  const int zs = G.planar() ? 0 : reach;
  for (int dz = -zs; dz <= zs; ++dz)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        if (!G.inside(cx + dx, cy + dy, cz + dz)) continue;
        const std::int64_t n = G.index(cx + dx, cy + dy, cz + dz);
        if (!settled(n)) continue;
        const Vec3 c_n = G.centre_W(n);
        Vec3 d = c_n - p_W;
        if (G.planar()) d.z() = 0.0;
        const double cost = g_[static_cast<std::size_t>(n)] + d.norm();
        if (cost < best && G.line_of_sight(p_W, c_n, true)) {
          best = cost;
          best_cell = n;
        }
      }
  return best_cell;
}

double NavigationField::distance_at(const Vec3& p_W) const {
  const std::int64_t c = query_cell(p_W);
  if (c < 0) return kInf;
  const std::int64_t p = parent_[static_cast<std::size_t>(c)];
  Vec3 d = position(p) - p_W;
  if (grid_->planar()) d.z() = 0.0;
  return g_[static_cast<std::size_t>(p)] + d.norm();
}

bool NavigationField::lookahead(const Vec3& p_W, Vec3* point_W) const {
  const std::int64_t c = query_cell(p_W);
  if (c < 0) return false;
  const std::int64_t p = parent_[static_cast<std::size_t>(c)];
  *point_W = position(p);
  // The parent's parent, where p_W sees it within twice the reach: one check that straightens
  // the chain of relays the reach leaves in open space, and cuts a corner the cell's own parent
  // only saw from the cell's centre.
  const std::int64_t pp = parent_[static_cast<std::size_t>(p)];
  if (pp != p) {
    const Vec3 far = position(pp);
    const double reach = lookahead_reach();
    Vec3 d = far - p_W;
    if (grid_->planar()) d.z() = 0.0;
    // A goal in a soft-blocked cell is seen past the soft cells, as its seeds saw it.
    const bool soft_goal = pp == goal_cell_ && grid_->blocked(goal_cell_);
    if (d.squaredNorm() <= reach * reach && grid_->line_of_sight(p_W, far, soft_goal))
      *point_W = far;
  }
  return true;
}

}  // namespace cmasim::planner
