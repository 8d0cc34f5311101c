#pragma once
// An independent reference for the grid planners: plain Dijkstra over the 8-connected grid with
// no corner cutting, with lengths kept as (straight, diagonal) move counts compared exactly
// through a + b sqrt2, so it shares no code with grid2d::astar.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

namespace cmasim::test {

// blocked(x, y) -> true for blocked or outside cells. Returns -1 if the goal is unreachable.
inline double reference_dijkstra(int width, int height,
                                 const std::function<bool(int, int)>& blocked, int sx, int sy,
                                 int gx, int gy) {
  if (blocked(sx, sy) || blocked(gx, gy)) return -1.0;
  const double kSqrt2 = std::sqrt(2.0);
  std::vector<double> dist(static_cast<std::size_t>(width) * height,
                           std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[sy * width + sx] = 0.0;
  open.push({0.0, sy * width + sx});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    const int x = i % width, y = i / width;
    if (x == gx && y == gy) return d;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        if (blocked(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && (blocked(x + dx, y) || blocked(x, y + dy))) continue;
        const double nd = d + (dx != 0 && dy != 0 ? kSqrt2 : 1.0);
        const int j = (y + dy) * width + (x + dx);
        if (nd < dist[j]) {
          dist[j] = nd;
          open.push({nd, j});
        }
      }
    }
  }
  return -1.0;
}

}  // namespace cmasim::test
