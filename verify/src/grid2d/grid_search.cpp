#include "cmasim/planner/grid2d/grid_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cmasim::planner::grid2d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Move k: straight moves first, then diagonals (k >= 4). The order is part of the result: it
// decides which of two equally good parents a node keeps.
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
// The distance table is kept below this many entries (32 MiB); larger grids call std::hypot.
constexpr std::size_t kMaxDistanceTable = std::size_t{1} << 22;

}  // namespace

double octile(const Cell& a, const Cell& b) {
  const int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
  return std::max(dx, dy) + (std::numbers::sqrt2 - 1.0) * std::min(dx, dy);
}

GridSearcher::GridSearcher(const OccupancyGrid& grid)
    : width_(grid.width()),
      height_(grid.height()),
      stride_(grid.width() + 2),
      cell_(grid.cell_size()),
      origin_F_(grid.origin()) {
  const std::size_t padded = static_cast<std::size_t>(stride_) * (height_ + 2);
  blocked_.assign(padded, 1);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) blocked_[pad(x, y)] = grid.blocked(x, y) ? 1 : 0;
  // blocked_sum_[y * (w + 1) + x]: blocked cells in [0, x) x [0, y).
  blocked_sum_.assign(static_cast<std::size_t>(width_ + 1) * (height_ + 1), 0);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      blocked_sum_[static_cast<std::size_t>(y + 1) * (width_ + 1) + x + 1] =
          blocked_sum_[static_cast<std::size_t>(y) * (width_ + 1) + x + 1] +
          blocked_sum_[static_cast<std::size_t>(y + 1) * (width_ + 1) + x] -
          blocked_sum_[static_cast<std::size_t>(y) * (width_ + 1) + x] +
          (grid.blocked(x, y) ? 1 : 0);
  moves_.assign(padded, 0);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      if (grid.blocked(x, y)) continue;
      std::uint8_t m = 0;
      for (int k = 0; k < 8; ++k) {
        const int dx = kDx[k], dy = kDy[k];
        if (grid.blocked(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && (grid.blocked(x + dx, y) || grid.blocked(x, y + dy))) continue;
        m = static_cast<std::uint8_t>(m | (1u << k));
      }
      moves_[pad(x, y)] = m;
    }
  nodes_.assign(padded, Node{kInf, -1, 0});
  ring_.resize(kRing);
  for (std::vector<OpenEntry>& b : ring_) b.reserve(64);
  overflow_.reserve(256);
  cells_.reserve(256);
}

void GridSearcher::build_distance_table() {
  // Built on the first Theta* query (A* does not need it). The table holds std::hypot's own
  // values, so lengths are bit-identical with and without it.
  const std::size_t table = static_cast<std::size_t>(width_) * height_;
  distance_built_ = true;
  if (table > kMaxDistanceTable) return;
  distance_.resize(table);
  for (int dy = 0; dy < height_; ++dy)
    for (int dx = 0; dx < width_; ++dx)
      distance_[static_cast<std::size_t>(dy) * width_ + dx] =
          std::hypot(static_cast<double>(dx), static_cast<double>(dy));
}

double GridSearcher::euclid(int dx, int dy) const {
  dx = std::abs(dx);
  dy = std::abs(dy);
  if (!distance_.empty()) return distance_[static_cast<std::size_t>(dy) * width_ + dx];
  return std::hypot(static_cast<double>(dx), static_cast<double>(dy));
}

void GridSearcher::next_generation() {
  // Stamps 2 gen and 2 gen + 1 belong to this query; on wrap-around every node is reset once.
  if (generation_ >= (std::numeric_limits<std::uint32_t>::max() >> 1) - 1) {
    for (Node& n : nodes_) n = Node{kInf, -1, 0};
    generation_ = 0;
  }
  ++generation_;
}

bool GridSearcher::line_of_sight(const Cell& a, const Cell& b) const {
  const auto inside = [&](const Cell& c) {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  };
  if (!inside(a) || !inside(b)) return false;
  return padded_los(a.x, a.y, b.x, b.y);
}

bool GridSearcher::padded_los(int ax, int ay, int bx, int by) const {
  // Every cell the walk below visits, corner checks included, lies in the bounding box of the
  // two cells: if that box holds no blocked cell (prefix sums, O(1)), there is line of sight.
  {
    const int x0 = std::min(ax, bx), x1 = std::max(ax, bx) + 1;
    const int y0 = std::min(ay, by), y1 = std::max(ay, by) + 1;
    const std::size_t w = static_cast<std::size_t>(width_) + 1;
    const std::int32_t* c = blocked_sum_.data();
    if (c[y1 * w + x1] - c[y0 * w + x1] - c[y1 * w + x0] + c[y0 * w + x0] == 0) return true;
  }
  const long dx = std::abs(bx - ax), dy = std::abs(by - ay);
  const int sx = bx > ax ? 1 : -1;
  const int sy_step = by > ay ? stride_ : -stride_;
  std::int32_t i = pad(ax, ay);
  const std::uint8_t* blocked = blocked_.data();
  if (blocked[i]) return false;
  long ix = 0, iy = 0;
  // The segment crosses the next vertical grid line at t = (ix + 1/2) / dx and the next
  // horizontal one at (iy + 1/2) / dy; compared without division, as in line_of_sight().
  long cross_x = dy, cross_y = dx;  // (1 + 2 ix) dy and (1 + 2 iy) dx
  while (ix < dx || iy < dy) {
    if (cross_x == cross_y) {
      if (blocked[i + sx] || blocked[i + sy_step]) return false;
      i += sx + sy_step;
      ++ix;
      ++iy;
      cross_x += 2 * dy;
      cross_y += 2 * dx;
    } else if (cross_x < cross_y) {
      i += sx;
      ++ix;
      cross_x += 2 * dy;
    } else {
      i += sy_step;
      ++iy;
      cross_y += 2 * dx;
    }
    if (blocked[i]) return false;
  }
  return true;
}

// The open list. Entries are ordered by f, then g (larger or smaller first), then index: a strict
// total order (an index is pushed again only with a smaller g), so this queue expands exactly
// as one binary heap over all entries would. f is cut into buckets of 1 / kBucketsPerUnit; the
// buckets from the current one on form a ring of kRing 4-ary heaps, and entries beyond the
// ring wait in an overflow heap until the ring reaches them. A* pushes f within 2 sqrt2 of the
// current (consistent heuristic), so its entries nearly always land in the ring's first few
// buckets, each a small heap. An entry below the current bucket (Theta* can push slightly
// lower f) joins the current bucket, whose heap still pops it first.
// A 4-ary heap on a vector ("later" = lower priority): fewer levels than a binary heap for the
// same order, so fewer cache lines and branches per operation.
template <class T, class L>
void heap4_push(std::vector<T>& h, const T& e, const L& later) {
  std::size_t i = h.size();
  h.push_back(e);
  while (i > 0) {
    const std::size_t parent = (i - 1) / 4;
    if (!later(h[parent], e)) break;
    h[i] = h[parent];
    i = parent;
  }
  h[i] = e;
}

template <class T, class L>
T heap4_pop(std::vector<T>& h, const L& later) {
  const T top = h.front();
  const T last = h.back();
  h.pop_back();
  const std::size_t n = h.size();
  if (n == 0) return top;
  std::size_t i = 0;
  while (true) {
    const std::size_t first = 4 * i + 1;
    if (first >= n) break;
    std::size_t best = first;
    const std::size_t end = std::min(first + 4, n);
    for (std::size_t c = first + 1; c < end; ++c)
      if (later(h[best], h[c])) best = c;
    if (!later(last, h[best])) break;
    h[i] = h[best];
    i = best;
  }
  h[i] = last;
  return top;
}

template <bool kLargerG>
struct GridSearcher::Later {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return kLargerG ? a.g < b.g : a.g > b.g;
    return a.index > b.index;
  }
};

long GridSearcher::bucket_of(double f) {
  return static_cast<long>(f * kBucketsPerUnit);
}

void GridSearcher::open_clear() {
  for (std::vector<OpenEntry>& b : ring_) b.clear();
  overflow_.clear();
  ring_count_ = 0;
  current_ = 0;
}

template <class L>
void GridSearcher::open_push(const OpenEntry& e, const L& later) {
  long b = bucket_of(e.f);
  if (ring_count_ == 0 && overflow_.empty()) current_ = b;
  if (b < current_) b = current_;
  if (b >= current_ + kRing) {
    heap4_push(overflow_, e, later);
    return;
  }
  std::vector<OpenEntry>& bucket = ring_[static_cast<std::size_t>(b % kRing)];
  heap4_push(bucket, e, later);
  ++ring_count_;
}

template <class L>
bool GridSearcher::open_pop(OpenEntry& out, const L& later) {
  while (true) {
    std::vector<OpenEntry>& bucket = ring_[static_cast<std::size_t>(current_ % kRing)];
    if (!bucket.empty()) {
      out = heap4_pop(bucket, later);
      --ring_count_;
      return true;
    }
    if (ring_count_ == 0) {
      if (overflow_.empty()) return false;
      current_ = std::max(current_ + 1, bucket_of(overflow_.front().f));
    } else {
      ++current_;
    }
    // The ring now reaches one bucket further: move in what waited for it.
    while (!overflow_.empty() && bucket_of(overflow_.front().f) < current_ + kRing) {
      const OpenEntry e = heap4_pop(overflow_, later);
      const long b = std::max(current_, bucket_of(e.f));
      std::vector<OpenEntry>& target = ring_[static_cast<std::size_t>(b % kRing)];
      heap4_push(target, e, later);
      ++ring_count_;
    }
  }
}

template <bool kAnyAngle, bool kLargerG>
bool GridSearcher::search(const Cell& start, const Cell& goal) {
  found_ = false;
  length_ = 0.0;
  expanded_ = 0;
  cells_.clear();
  const auto inside = [&](const Cell& c) {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  };
  if (!inside(start) || !inside(goal) || blocked_[pad(start.x, start.y)] ||
      blocked_[pad(goal.x, goal.y)])
    return false;
  next_generation();
  const std::uint32_t reached = 2 * generation_, closed = reached + 1;
  // The binary heap's order: "later" entries are expanded later. A strict total order (an index
  // is pushed again only with a smaller g), so any correct heap expands in the same order.
  const Later<kLargerG> later;
  const int gx = goal.x, gy = goal.y;
  const auto h = [&](int x, int y) {
    if constexpr (kAnyAngle) {
      return euclid(x - gx, y - gy);
    } else {
      const int dx = std::abs(x - gx), dy = std::abs(y - gy);
      return std::max(dx, dy) + (std::numbers::sqrt2 - 1.0) * std::min(dx, dy);
    }
  };
  const std::int32_t stride = stride_;
  const std::int32_t offset[8] = {1,          -1,         stride,      -stride,
                                  1 + stride, 1 - stride, -1 + stride, -1 - stride};
  const std::int32_t start_index = pad(start.x, start.y);
  const std::int32_t goal_index = pad(goal.x, goal.y);
  Node* nodes = nodes_.data();
  nodes[start_index] = Node{0.0, start_index, reached};
  open_clear();
  open_push({h(start.x, start.y), 0.0, start_index}, later);
  OpenEntry top;
  while (open_pop(top, later)) {
    Node& cur = nodes[top.index];
    if (cur.stamp == closed || top.g != cur.g) continue;  // stale entry
    cur.stamp = closed;
    ++expanded_;
    if (top.index == goal_index) {
      finish(goal_index, kAnyAngle);
      return true;
    }
    const int cx = top.index % stride - 1, cy = top.index / stride - 1;
    const std::int32_t p = cur.parent;
    const int px = p % stride - 1, py = p / stride - 1;
    const double g_cur = cur.g;
    const double g_par = nodes[p].g;
    const bool has_parent = p != top.index;
    unsigned moves = moves_[top.index];
    for (int k = 0; moves != 0; ++k, moves >>= 1) {
      if (!(moves & 1u)) continue;
      const std::int32_t ni = top.index + offset[k];
      Node& n = nodes[ni];
      const bool seen = n.stamp == reached;
      if (n.stamp == closed) continue;
      const double g_old = seen ? n.g : kInf;
      const double step = g_cur + (k < 4 ? 1.0 : std::numbers::sqrt2);
      double candidate = step;
      std::int32_t parent = top.index;
      const int nx = cx + kDx[k], ny = cy + kDy[k];
      if constexpr (kAnyAngle) {
        if (has_parent) {
          // Theta*'s path 2: straight from the grandparent, if in line of sight. When neither
          // path could improve on the node's g, the (costly) sight line cannot matter.
          const double shortcut = g_par + euclid(nx - px, ny - py);
          if ((shortcut < g_old || step < g_old) && padded_los(px, py, nx, ny)) {
            candidate = shortcut;
            parent = p;
          }
        }
      }
      if (candidate < g_old) {
        n = Node{candidate, parent, reached};
        open_push({candidate + h(nx, ny), candidate, ni}, later);
      }
    }
  }
  return false;
}

void GridSearcher::finish(std::int32_t goal_index, bool any_angle) {
  found_ = true;
  for (std::int32_t i = goal_index;; i = nodes_[i].parent) {
    cells_.push_back({i % stride_ - 1, i / stride_ - 1});
    if (nodes_[i].parent == i) break;
  }
  std::reverse(cells_.begin(), cells_.end());
  // Sum straight and diagonal moves separately so octile lengths come out exact to rounding.
  long straight = 0, diagonal = 0;
  double any = 0.0;
  for (std::size_t i = 1; i < cells_.size(); ++i) {
    const Cell& a = cells_[i - 1];
    const Cell& b = cells_[i];
    if (any_angle) {
      any += euclid(a.x - b.x, a.y - b.y);
    } else if (a.x != b.x && a.y != b.y) {
      ++diagonal;
    } else {
      ++straight;
    }
  }
  const double cell_units = any_angle ? any : straight + diagonal * std::numbers::sqrt2;
  length_ = cell_units * cell_;
}

bool GridSearcher::astar(const Cell& start, const Cell& goal, TieBreak tie) {
  return tie == TieBreak::LargerG ? search<false, true>(start, goal)
                                  : search<false, false>(start, goal);
}

bool GridSearcher::theta_star(const Cell& start, const Cell& goal, TieBreak tie) {
  if (!distance_built_) build_distance_table();
  return tie == TieBreak::LargerG ? search<true, true>(start, goal)
                                  : search<true, false>(start, goal);
}

GridPath GridSearcher::path() const {
  GridPath p;
  p.found = found_;
  p.length = length_;
  p.expanded = expanded_;
  p.cells = cells_;
  p.points_F.reserve(cells_.size());
  for (const Cell& c : cells_) p.points_F.push_back(origin_F_ + cell_ * Vec2(c.x + 0.5, c.y + 0.5));
  return p;
}

bool line_of_sight(const OccupancyGrid& grid, const Cell& a, const Cell& b) {
  const long dx = std::abs(b.x - a.x), dy = std::abs(b.y - a.y);
  const int sx = b.x > a.x ? 1 : -1, sy = b.y > a.y ? 1 : -1;
  int x = a.x, y = a.y;
  if (grid.blocked(x, y)) return false;
  long ix = 0, iy = 0;
  while (ix < dx || iy < dy) {
    // The segment crosses the next vertical line at t = (ix + 1/2) / dx and the next
    // horizontal one at (iy + 1/2) / dy; compare without division.
    const long cross_x = (1 + 2 * ix) * dy, cross_y = (1 + 2 * iy) * dx;
    if (cross_x == cross_y) {
      if (grid.blocked(x + sx, y) || grid.blocked(x, y + sy)) return false;
      x += sx;
      y += sy;
      ++ix;
      ++iy;
    } else if (cross_x < cross_y) {
      x += sx;
      ++ix;
    } else {
      y += sy;
      ++iy;
    }
    if (grid.blocked(x, y)) return false;
  }
  return true;
}

GridPath astar(const OccupancyGrid& grid, const Cell& start, const Cell& goal, TieBreak tie) {
  GridSearcher s(grid);
  s.astar(start, goal, tie);
  return s.path();
}

GridPath theta_star(const OccupancyGrid& grid, const Cell& start, const Cell& goal, TieBreak tie) {
  GridSearcher s(grid);
  s.theta_star(start, goal, tie);
  return s.path();
}

}  // namespace cmasim::planner::grid2d
