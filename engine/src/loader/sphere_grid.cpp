#include "loader/sphere_grid.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::loader {

SphereGrid::SphereGrid(double cell) : cell_(cell > 0.0 && std::isfinite(cell) ? cell : 1.0) {}

std::int64_t SphereGrid::cell_index(double x) const {
  // Clamped so that far-away points cannot overflow the key packing.
  const double i = std::floor(x / cell_);
  return static_cast<std::int64_t>(std::clamp(i, -1.0e6, 1.0e6));
}

std::uint64_t SphereGrid::key(std::int64_t ix, std::int64_t iy, std::int64_t iz) const {
  const auto u = [](std::int64_t v) {
    return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF;
  };
  return (u(ix) << 42) | (u(iy) << 21) | u(iz);
}

void SphereGrid::add(const Vec3& c, double r, int id) {
  const int index = static_cast<int>(items_.size());
  items_.push_back({c, r, id});
  if (r > 0.5 * cell_) {
    large_.push_back(index);
    return;
  }
  small_max_radius_ = std::max(small_max_radius_, r);
  cells_[key(cell_index(c.x()), cell_index(c.y()), cell_index(c.z()))].push_back(index);
}

int SphereGrid::find_overlap(const Vec3& c, double r) const {
  int found = -1;
  any_overlap(c, r, [&found](int i) {
    found = i;
    return true;
  });
  return found;
}

}  // namespace cmasim::loader
