#include "output/proximity.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim {

Proximity::Proximity(const WorldSpec& spec, double range) : spec_(spec), range_(range) {
  drone_radius_.reserve(spec.drones.size());
  for (const DroneSpec& d : spec.drones)
    drone_radius_.push_back(spec.models[d.model].bounding_radius());
  obstacle_radius_.reserve(spec.obstacles.size());
  for (const ObstacleSpec& o : spec.obstacles) {
    const double r = o.geometry.bounding_radius;
    obstacle_radius_.push_back(r);
    max_obstacle_radius_ = std::max(max_obstacle_radius_, r);
  }
  // Drones: cells as large as the range, so a query box spans at most 3 cells per axis.
  // (Measured on swarm-arena-v1: faster than cells twice as large, and than storing each item's
  // reach box in every cell it overlaps to look up one cell per query.)
  // Obstacles: a nearest search in rings of cells (SpatialHash::for_each_by_ring) that stops as
  // soon as nothing unvisited can be nearer, so its cost follows the distance to the nearest
  // obstacle, not the range: cells about the size of two obstacles side by side, and no smaller
  // than a quarter of the reach (a 5 m range over sparse obstacles would visit too many empty
  // cells). With the 5 m range of the flight plot, a box query visited most of a 20 m arena's
  // obstacles for every drone: 15 % of a 1000-drone run (perf).
  double max_drone_radius = 0.0;
  for (double r : drone_radius_) max_drone_radius = std::max(max_drone_radius, r);
  const double reach = range_ + max_obstacle_radius_ + max_drone_radius;
  obstacle_cell_ = std::max(reach / 4.0, 2.0 * (max_obstacle_radius_ + max_drone_radius));
  drone_p_W_.resize(spec.drones.size());
  obstacle_p_W_.resize(spec.obstacles.size());
  const std::size_t n = spec.drones.size(), m = spec.obstacles.size();
  drone_grid_.reserve(n, n, std::max<std::size_t>(1024, 4 * n) + 1);
  obstacle_grid_.reserve(m, m, std::max<std::size_t>(1024, 4 * m) + 1);
}

void Proximity::compute(const SimState& state, std::vector<double>& separation,
                        std::vector<double>& clearance, std::span<int> community_collisions,
                        std::span<const char> skip) {
  for (int& c : community_collisions) c = 0;
  const bool pairs = !community_collisions.empty();
  const int n = static_cast<int>(state.drones.size());
  separation.assign(n, kNone);
  compute_clearance(state, clearance);  // also fills drone_p_W_
  drone_grid_.build_points(drone_p_W_, range_, false);
  const Vec3 drone_box = Vec3::Constant(range_);
  for (int i = 0; i < n; ++i) {
    const Vec3& p = drone_p_W_[i];
    drone_grid_.for_each_in_box(p - drone_box, p + drone_box, [&](int j) {
      if (j == i) return;
      const double d2 = (drone_p_W_[j] - p).squaredNorm();
      if (d2 <= range_ * range_) separation[i] = std::min(separation[i], std::sqrt(d2));
      if (pairs && j > i) {
        const double touch = drone_radius_[i] + drone_radius_[j];
        const int c = spec_.drones[i].community;
        if (d2 < touch * touch && spec_.drones[j].community == c &&
            (skip.empty() || (!skip[i] && !skip[j])) &&
            static_cast<std::size_t>(c) < community_collisions.size())
          ++community_collisions[c];
      }
    });
  }
}

void Proximity::compute_clearance(const SimState& state, std::vector<double>& clearance) {
  const int n = static_cast<int>(state.drones.size());
  const int m = static_cast<int>(state.obstacles.size());
  clearance.assign(n, kNone);
  for (int i = 0; i < n; ++i) drone_p_W_[i] = state.drones[i].p_WB;
  for (int j = 0; j < m; ++j) obstacle_p_W_[j] = state.obstacles[j].p_WO;
  obstacle_grid_.build_points(obstacle_p_W_, obstacle_cell_, false);
  for (int i = 0; i < n; ++i) clearance[i] = nearest_clearance(state, i, range_);
}

double Proximity::nearest_clearance(const SimState& state, int i, double limit) const {
  const Vec3& p = drone_p_W_[i];
  double best = kNone;
  // An obstacle whose centre is at least `centre` away is at least centre - its radius away
  // from p, and its clearance is that minus the drone's radius.
  const double margin = max_obstacle_radius_ + drone_radius_[i];
  obstacle_grid_.for_each_by_ring(
      p,
      [&](int j) {
        // Cheap reject: the obstacle's bounding sphere is beyond the limit.
        const double reach = limit + drone_radius_[i] + obstacle_radius_[j];
        if ((obstacle_p_W_[j] - p).squaredNorm() > reach * reach) return;
        const ObstacleState& s = state.obstacles[j];
        const double d =
            signed_distance_W(spec_.obstacles[j], s.p_WO, s.q_WO, p) - drone_radius_[i];
        if (d <= limit) best = std::min(best, d);
      },
      [&](double centre) { return centre - margin <= std::min(best, limit); });
  return best;
}

double Proximity::nearest_separation(int i, double limit) const {
  const Vec3& p = drone_p_W_[i];
  double best2 = kNone;
  drone_grid_.for_each_by_ring(
      p,
      [&](int j) {
        if (j != i) best2 = std::min(best2, (drone_p_W_[j] - p).squaredNorm());
      },
      [&](double centre) { return centre * centre <= std::min(best2, limit * limit); });
  const double d = std::sqrt(best2);
  return d <= limit ? d : kNone;
}

}  // namespace cmasim
