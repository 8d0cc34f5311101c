#pragma once
// The "A* in intervals" baseline of the seed paper's introduction: every `replan` seconds each
// member runs A* on a uniform grid of the arena (cell size `cell`) with the obstacles frozen at
// their current positions and grown by the vehicle radius, then follows that path at vmax,
// ramping the speed down inside braking_distance of the goal.
//
// Grid: 3D over the whole arena (26-connected), or, with `planar`, one layer (8-connected) with z
// ignored. Obstacles are grown by the vehicle radius and rasterised conservatively: a cell is
// blocked when any part of it may lie within the radius of a shape (its centre is within radius +
// half the cell diagonal). The vehicle pursues the point one step ahead along the polyline of
// cell centres (which stays inside free cells), so it cuts corners by less than vmax dt. The start
// and goal cells are always treated as free (the vehicle may start in a grown region). Step costs
// are Euclidean; the heuristic is the octile distance (the exact cost of a grid path in free space,
// so admissible and consistent; inflated by 1e-6 to break ties toward deeper nodes), so paths are
// shortest on the grid to within 1e-6. Other vehicles are not obstacles for this baseline. Storage
// (grid, open list, paths) is allocated when the arena is first seen (or changes) and reused; a
// grid larger than kMaxCells cells gets coarser cells instead.
#include <cstdint>
#include <vector>

#include "cmasim/planner/planner.hpp"

namespace cmasim::planner {

class AStarIntervalsPlanner final : public Planner {
 public:
  static constexpr std::size_t kMaxCells = std::size_t{1} << 22;

  AStarIntervalsPlanner(const PlannerConfig& config, int member_count);
  void plan(const Snapshot& snapshot, const CommunityTask& task, double dt,
            std::span<PlanOutput> out) override;
  std::string_view name() const override { return "astar-intervals"; }
  void prepare(const ArenaBounds& arena, std::size_t /*agents*/,
               std::size_t /*obstacles*/) override {
    reserve(arena);
  }

  // Sizes the grid for this arena now (plan() does it on first use otherwise).
  void reserve(const ArenaBounds& arena);

  // The path member `slot` currently follows (world points, goal last), for tests and drawing.
  const std::vector<Vec3>& path(int slot) const { return members_[slot].path; }
  double cell_size() const { return cell_; }

 private:
  struct Member {
    std::vector<Vec3> path;
    std::size_t next = 0;
    double t_plan = 0.0;
    bool planned = false, found = false;
    Vec3 goal = Vec3::Zero();
  };
  int cell_of(const Vec3& p) const;
  Vec3 centre_of(int c) const;
  void mark_blocked(const Snapshot& snapshot, double radius);
  bool search(int start, int goal, std::vector<Vec3>& path, const Vec3& start_W,
              const Vec3& goal_W);
  void heap_push(int c);
  int heap_pop();
  void heap_up(int i);
  void heap_down(int i);

  PlannerConfig config_;
  std::vector<Member> members_;
  ArenaBounds arena_{};
  bool sized_ = false;
  double cell_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<std::uint8_t> blocked_;
  std::vector<float> g_, f_;
  std::vector<std::int32_t> parent_, heap_pos_, heap_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t generation_ = 0;
  std::size_t heap_size_ = 0;
  std::vector<int> trace_;
};

}  // namespace cmasim::planner
