#include "loader/sphere_grid.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::loader {

SphereGrid::SphereGrid(double cell) : cell0_(cell > 0.0 && std::isfinite(cell) ? cell : 1.0) {}

std::int64_t SphereGrid::cell_index(double x, double cell) {
  // Clamped so that far-away points cannot overflow the key packing (clamping keeps neighbours
  // neighbours, so queries stay exact; only far points share cells).
  const double i = std::floor(x / cell);
  return static_cast<std::int64_t>(std::clamp(std::isnan(i) ? 0.0 : i, -1.0e6, 1.0e6));
}

std::uint64_t SphereGrid::key(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  const auto u = [](std::int64_t v) {
    return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF;
  };
  return (u(ix) << 42) | (u(iy) << 21) | u(iz);
}

void SphereGrid::add(const Vec3& c, double r, int id) {
  const int index = static_cast<int>(items_.size());
  items_.push_back({c, r, id});
  // The finest level whose cells hold the sphere's diameter (the last one holds the rest).
  int level = 0;
  double cell = cell0_;
  while (level + 1 < kLevels && cell < 2.0 * r) ++level, cell *= 2.0;
  while (static_cast<int>(levels_.size()) <= level) {
    Level l;
    l.cell = cell0_ * std::ldexp(1.0, static_cast<int>(levels_.size()));
    levels_.push_back(std::move(l));
  }
  Level& l = levels_[level];
  l.max_radius = std::max(l.max_radius, r);
  l.items.push_back(index);
  next_.push_back(-1);
  l.insert(key(cell_index(c.x(), l.cell), cell_index(c.y(), l.cell), cell_index(c.z(), l.cell)),
           index, next_);
}

namespace {
std::size_t slot_of(std::uint64_t key, std::size_t mask) {
  // SplitMix64's finaliser: every key bit reaches the low bits (a plain multiply left the x
  // index out of them, so a row of cells along x probed one long cluster).
  key ^= key >> 30;
  key *= 0xBF58476D1CE4E5B9ull;
  key ^= key >> 27;
  key *= 0x94D049BB133111EBull;
  key ^= key >> 31;
  return static_cast<std::size_t>(key) & mask;
}
}  // namespace

int SphereGrid::Level::head(std::uint64_t key) const {
  if (keys.empty()) return -1;
  const std::size_t mask = keys.size() - 1;
  for (std::size_t s = slot_of(key, mask);; s = (s + 1) & mask) {
    if (keys[s] == key) return heads[s];
    if (keys[s] == kEmpty) return -1;
  }
}

void SphereGrid::Level::insert(std::uint64_t key, int index, std::vector<int>& next) {
  // At most half full, so probes stay short and an empty slot always exists.
  if (2 * (items.size() + 1) > keys.size()) {
    std::vector<std::uint64_t> old_keys(std::max<std::size_t>(64, 4 * keys.size()), kEmpty);
    std::vector<int> old_heads(old_keys.size(), -1);
    old_keys.swap(keys);
    old_heads.swap(heads);
    const std::size_t mask = keys.size() - 1;
    for (std::size_t o = 0; o < old_keys.size(); ++o) {
      if (old_keys[o] == kEmpty) continue;
      std::size_t s = slot_of(old_keys[o], mask);
      while (keys[s] != kEmpty) s = (s + 1) & mask;
      keys[s] = old_keys[o];
      heads[s] = old_heads[o];
    }
  }
  const std::size_t mask = keys.size() - 1;
  std::size_t s = slot_of(key, mask);
  while (keys[s] != kEmpty && keys[s] != key) s = (s + 1) & mask;
  if (keys[s] == kEmpty) {
    keys[s] = key;
  } else {
    next[index] = heads[s];
  }
  heads[s] = index;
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
