#pragma once
// A uniform hash grid of spheres, for overlap queries while placing obstacles and checking
// spawns (a world may hold up to 1e5 of each, so pairwise checks would be too slow).
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "cmasim/engine/world_spec.hpp"

namespace cmasim::loader {

class SphereGrid {
 public:
  // `cell` should be about twice the typical radius [m].
  explicit SphereGrid(double cell);
  void add(const Vec3& centre, double radius, int id);
  // The index (in order of add) of a sphere overlapping this one (|c - c_i| < r + r_i), or -1.
  int find_overlap(const Vec3& centre, double radius) const;
  int id(int index) const { return items_[index].id; }

 private:
  std::uint64_t key(std::int64_t ix, std::int64_t iy, std::int64_t iz) const;
  std::int64_t cell_index(double x) const;
  struct Item {
    Vec3 centre;
    double radius;
    int id;
  };
  double cell_;
  double small_max_radius_ = 0.0;  // largest radius among the items in cells_
  std::vector<Item> items_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
  std::vector<int> large_;  // items larger than half a cell, checked one by one
};

}  // namespace cmasim::loader
