#include "cmasim/planner/spatial_hash.hpp"

#include <limits>

namespace cmasim::planner {

void SpatialHash::reserve(std::size_t items, std::size_t entries, std::size_t cells) {
  item_cell_.reserve(items);
  entries_.reserve(std::max(items, entries));
  start_.reserve(cells + 1);
}

void SpatialHash::layout(Vec3 lo, Vec3 hi, double cell, bool planar, std::size_t item_count) {
  // Enough cells to keep them sparse, few enough that a build stays O(items).
  const double max_cells = static_cast<double>(std::max<std::size_t>(1024, 4 * item_count));
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1.0;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]) || hi[k] < lo[k]) lo[k] = hi[k] = 0.0;
  if (planar) lo.z() = hi.z() = 0.0;
  double count = 0.0;
  for (int attempt = 0; attempt < 64; ++attempt) {
    count = 1.0;
    for (int k = 0; k < 3; ++k) count *= std::floor((hi[k] - lo[k]) / cell) + 1.0;
    if (count <= max_cells) break;
    cell *= std::cbrt(count / max_cells) * 1.01;
  }
  cell_ = cell;
  inv_cell_ = 1.0 / cell;
  origin_ = lo;
  cells_ = 1;
  for (int k = 0; k < 3; ++k) {
    n_[k] = static_cast<int>(std::floor((hi[k] - lo[k]) / cell)) + 1;
    if (planar && k == 2) n_[k] = 1;
    cells_ *= static_cast<std::size_t>(n_[k]);
  }
}

void SpatialHash::build_points(std::span<const Vec3> p_W, double cell, bool planar) {
  const std::size_t n = p_W.size();
  if (n == 0) {
    cells_ = 0;
    return;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  for (const Vec3& p : p_W)
    if (p.allFinite()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  layout(lo, hi, cell, planar, n);
  start_.assign(cells_ + 1, 0);
  item_cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = p_W[i];
    const std::size_t c =
        (static_cast<std::size_t>(coord(p.z(), 2)) * n_[1] + coord(p.y(), 1)) * n_[0] +
        coord(p.x(), 0);
    item_cell_[i] = static_cast<std::uint32_t>(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < cells_; ++c) start_[c + 1] += start_[c];
  entries_.resize(n);
  // Scatter in index order: each cell's items stay sorted by index. item_cell_ doubles as the
  // running cursor afterwards, so the scatter reuses no extra storage.
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = item_cell_[i];
    entries_[start_[c]++] = static_cast<std::uint32_t>(i);
  }
  // start_[c] now holds the end of cell c: shift back to get the beginnings.
  for (std::size_t c = cells_; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

void SpatialHash::build_boxes(std::span<const Vec3> lo_W, std::span<const Vec3> hi_W, double cell,
                              bool planar) {
  const std::size_t n = lo_W.size();
  if (n == 0) {
    cells_ = 0;
    return;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  for (std::size_t i = 0; i < n; ++i)
    if (lo_W[i].allFinite() && hi_W[i].allFinite()) {
      lo = lo.cwiseMin(lo_W[i]);
      hi = hi.cwiseMax(hi_W[i]);
    }
  layout(lo, hi, cell, planar, n);
  start_.assign(cells_ + 1, 0);
  auto range = [&](std::size_t i, int a[3], int b[3]) {
    for (int k = 0; k < 3; ++k) {
      a[k] = coord(lo_W[i][k], k);
      b[k] = coord(hi_W[i][k], k);
    }
  };
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!lo_W[i].allFinite() || !hi_W[i].allFinite()) continue;
    int a[3], b[3];
    range(i, a, b);
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x) {
          ++start_[(static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + x + 1];
          ++total;
        }
  }
  for (std::size_t c = 0; c < cells_; ++c) start_[c + 1] += start_[c];
  entries_.resize(total);
  for (std::size_t i = 0; i < n; ++i) {
    if (!lo_W[i].allFinite() || !hi_W[i].allFinite()) continue;
    int a[3], b[3];
    range(i, a, b);
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x)
          entries_[start_[(static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + x]++] =
              static_cast<std::uint32_t>(i);
  }
  for (std::size_t c = cells_; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

}  // namespace cmasim::planner
