#include "loader/spawn_checks.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::loader {

int grid_columns(int count) {
  int cols = 1;
  while (static_cast<long long>(cols) * cols < count) ++cols;
  return cols;
}

Vec3 grid_offset(int i, int count, double spacing) {
  const int cols = grid_columns(count);
  return Vec3((i % cols) * spacing, (i / cols) * spacing, 0.0);
}

bool inside_arena(const ArenaSpec& arena, const Vec3& p, double radius) {
  return (p.array() >= radius).all() && (p.array() <= arena.size.array() - radius).all();
}

}  // namespace cmasim::loader
