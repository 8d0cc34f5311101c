#pragma once
// Global guidance for the reactive planners: the geodesic to a goal through the *static*
// geometry (the arena's walls, floor and ceiling, and every obstacle that never moves), so that a
// wall between a vehicle and its goal is a detour, not a local minimum.
//
// Two pieces of plain data, built once outside the tick:
//   GuidanceGrid    the static geometry on a regular grid of cubes (planar: squares), each cell
//                   free or blocked; a cell is blocked when its centre lies closer than
//                   `inflate` (the vehicle's bounding radius plus a margin) to a static shape or
//                   to an arena face, or outside the arena. A blocked cell is *hard* when its
//                   centre lies closer than the bounding radius less half a cell, or than half
//                   a cell (the vehicle cannot be there), else *soft* (only the margin is
//                   missing).
//   NavigationField a search out of the goal over the free cells: for each settled cell its
//                   any-angle distance to the goal [m] and its parent, a cell in line of sight
//                   of it, at most 16 cells away, that lies on its shortest path (Lazy Theta*,
//                   Nash, Koenig and Tovey 2010, run backwards from the goal). The parent's
//                   centre is the look-ahead point: the next corner of the geodesic, or the goal
//                   itself once it is in sight.
// Soft cells are crossed too, at three times their length and by grid steps only, so that a gap
// narrower than the margin (but wider than the vehicle) is a costly way through, not a wall;
// only hard cells stop the search.
// The search settles cells in order of distance (plus, optionally, a consistent heuristic
// toward one start, which focuses a single-query search); settle_all() fills every reachable
// cell, settle() continues only until a given cell is settled. Queries are O(1) and const.
//
// Bounds: a grid holds at most kMaxGuidanceCells cells; past that, building returns an error and
// allocates nothing. A field costs kGuidanceFieldBytesPerCell bytes per cell of its grid.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cmasim/planner/types.hpp"

namespace cmasim::planner {

inline constexpr std::int64_t kMaxGuidanceCells = std::int64_t{1} << 24;  // 16.8 M cells
inline constexpr std::int64_t kGuidanceFieldBytesPerCell = 13;            // distance, parent, state
// The fields of one GuidanceSet together search at most this many cells (a few seconds), so that
// no world file can make the loader search for minutes.
inline constexpr std::int64_t kMaxGuidanceSearchCells = std::int64_t{1} << 24;
// The fields of one GuidanceSet together use at most this much memory.
inline constexpr std::int64_t kMaxGuidanceBytes = std::int64_t{2} << 30;  // 2 GiB

class GuidanceGrid {
 public:
  GuidanceGrid() = default;

  // An all-free grid of nx x ny x nz cells of edge `cell` [m], whose lowest corner is origin_W.
  // planar: nz must be 1, and z is ignored by every query. Returns an error, and leaves the grid
  // empty, when a count is not positive or the total exceeds kMaxGuidanceCells.
  std::string reset(const Vec3& origin_W, double cell, int nx, int ny, int nz, bool planar);

  // The arena and the static obstacles, grown by `inflate` [m] (hard within `hard` <= inflate),
  // on cells of edge `cell` [m] covering the arena; the arena's faces are grown too unless
  // grow_arena is false (then they only bound the centre). Returns an error (and allocates
  // nothing) past the bounds.
  std::string build(const ArenaBounds& arena, std::span<const ObstacleState> static_obstacles,
                    double cell, double inflate, double hard, bool planar, bool grow_arena = true);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  double cell() const { return cell_; }
  bool planar() const { return planar_; }
  double inflate() const { return inflate_; }
  std::int64_t size() const { return static_cast<std::int64_t>(blocked_.size()); }
  bool empty() const { return blocked_.empty(); }

  std::int64_t index(int x, int y, int z) const {
    return (static_cast<std::int64_t>(z) * ny_ + y) * nx_ + x;
  }
  bool inside(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < nx_ && y < ny_ && z < nz_;
  }
  // Outside the grid counts as blocked.
  bool blocked(int x, int y, int z) const {
    return !inside(x, y, z) || blocked_[static_cast<std::size_t>(index(x, y, z))] != 0;
  }
  bool blocked(std::int64_t i) const { return blocked_[static_cast<std::size_t>(i)] != 0; }
  bool hard(std::int64_t i) const { return blocked_[static_cast<std::size_t>(i)] == kHard; }
  // Marks a cell hard-blocked (b) or free.
  void set_blocked(int x, int y, int z, bool b) {
    blocked_[static_cast<std::size_t>(index(x, y, z))] = b ? kHard : kFree;
  }
  void coords(std::int64_t i, int* x, int* y, int* z) const {
    *x = static_cast<int>(i % nx_);
    *y = static_cast<int>((i / nx_) % ny_);
    *z = static_cast<int>(i / (static_cast<std::int64_t>(nx_) * ny_));
  }
  // The cell holding p_W (its index), or -1 outside the grid.
  std::int64_t cell_of(const Vec3& p_W) const;
  Vec3 centre_W(std::int64_t i) const;

  // True if the segment a_W - b_W crosses no blocked cell (only hard ones, if hard_only); cells
  // it only touches at an edge or a corner count as crossed, so a line never slips between two
  // blocked cells. The grid's outside counts as hard.
  bool line_of_sight(const Vec3& a_W, const Vec3& b_W, bool hard_only = false) const;

 private:
  static constexpr std::uint8_t kFree = 0, kSoft = 1, kHard = 2;
  // line_of_sight in the plane z = 0, from and to points in cell units.
  bool line_of_sight_planar(double ax, double ay, double bx, double by, bool hard_only) const;
  bool stops(std::int64_t i, bool hard_only) const {
    const std::uint8_t v = blocked_[static_cast<std::size_t>(i)];
    return hard_only ? v == kHard : v != kFree;
  }
  Vec3 origin_W_ = Vec3::Zero();
  double cell_ = 1.0;
  double inflate_ = 0.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  bool planar_ = false;
  std::vector<std::uint8_t> blocked_;
};

enum class FieldStatus : std::uint8_t {
  Ready,        // the goal's cell is free, or soft-blocked: the search can run
  GoalBlocked,  // the goal lies in a hard-blocked cell
  GoalOutside,  // the goal lies outside the grid
};

class NavigationField {
 public:
  // A search out of goal_W over `grid` (which must outlive the field). Allocates the field.
  // A goal in a soft-blocked cell (nearer static geometry than the margin) is joined to the
  // free space by the straight lines to every cell it sees within the margin's reach.
  FieldStatus reset(const GuidanceGrid* grid, const Vec3& goal_W);
  // Focuses the search on one start: cells are settled in order of distance + straight-line
  // distance to start_W (A*-like). settle() of any cell stays correct; only the order changes.
  void focus_on(const Vec3& start_W);

  // Settles every cell reachable from the goal.
  void settle_all();
  // Continues the search until cell i is settled or nothing reachable is left. Returns whether
  // cell i is settled (reachable).
  bool settle(std::int64_t i);

  const GuidanceGrid& grid() const { return *grid_; }
  const Vec3& goal_W() const { return goal_W_; }
  bool settled(std::int64_t i) const { return state_[static_cast<std::size_t>(i)] == kClosed; }
  // Any-angle distance from cell i's centre to the goal [m] (soft cells counted three times);
  // +inf if not settled.
  double distance(std::int64_t i) const;
  // The geodesic distance from p_W to the goal [m]: its cell's distance plus the offset from the
  // cell centre; a point in a blocked or unsettled cell takes its best settled neighbour's.
  // +inf where no settled cell is near.
  double distance_at(const Vec3& p_W) const;
  // The look-ahead point from p_W: the parent of p_W's cell (the next corner of the geodesic),
  // or the goal itself where it is the parent. False where no settled cell is near p_W.
  bool lookahead(const Vec3& p_W, Vec3* point_W) const;

  std::int64_t settled_count() const { return settled_count_; }
  // How far lookahead() may reach past a cell's parent: twice the parent reach [m].
  double lookahead_reach() const { return 2.0 * kParentReach * grid_->cell(); }

 private:
  // kSeed: queued with the goal as its parent, its line of sight already checked.
  static constexpr std::uint8_t kNew = 0, kOpen = 1, kClosed = 2, kSeed = 3;
  // A parent is taken over only within this many cells, which bounds each line-of-sight check;
  // paths stay any-angle, as chains of segments up to this long.
  static constexpr double kParentReach = 16.0;
  // A step into a soft cell costs this many times its length.
  static constexpr double kSoftCost = 3.0;
  struct Entry {
    double f;
    std::int64_t index;
  };
  // The settled cell nearest p_W's cell: itself, or among its neighbours the one of least
  // distance; -1 if none.
  std::int64_t query_cell(const Vec3& p_W) const;
  double heuristic(std::int64_t i) const;
  // Where the search places cell i: its centre, except the goal's cell, which is the goal itself.
  Vec3 position(std::int64_t i) const;
  void push(std::int64_t i);
  void expand_one();
  void seed_soft_goal();
  double step_length(std::int64_t a, std::int64_t b) const;

  const GuidanceGrid* grid_ = nullptr;
  Vec3 goal_W_ = Vec3::Zero();
  std::int64_t goal_cell_ = -1;
  bool focused_ = false;
  Vec3 focus_W_ = Vec3::Zero();
  std::vector<double> g_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint8_t> state_;
  std::vector<Entry> heap_;
  std::int64_t settled_count_ = 0;
};

// Every grid and field a world's planners need, built once: one grid per distinct (cell,
// inflate), one field per distinct (grid, goal), shared by every vehicle that asks for it.
struct GuidanceRequest {
  Vec3 goal_W = Vec3::Zero();
  Vec3 start_W = Vec3::Zero();
  double radius = 0.0;   // the vehicle's bounding radius [m]: closer is hard-blocked
  double inflate = 0.0;  // the vehicle's bounding radius + the planner's margin [m]
  double cell = 0.2;     // [m]
  bool planar = false;
  bool arena_walls = true;  // the arena's faces are grown like obstacles (else they bound p only)
};

enum class GuidanceProblemKind : std::uint8_t { TooLarge, GoalBlocked, GoalOutside, Unreachable };
struct GuidanceProblem {
  std::size_t request = 0;  // index into the requests
  GuidanceProblemKind kind = GuidanceProblemKind::TooLarge;
  std::string message;
};

class GuidanceSet {
 public:
  // Builds every grid and field the requests need. A request with a problem gets no field.
  // Refuses (TooLarge, nothing allocated for it) a grid past kMaxGuidanceCells, or fields whose
  // bytes together would pass max_bytes or whose cells together would pass max_search_cells.
  std::vector<GuidanceProblem> build(const ArenaBounds& arena,
                                     std::span<const ObstacleState> static_obstacles,
                                     std::span<const GuidanceRequest> requests,
                                     std::int64_t max_bytes = kMaxGuidanceBytes,
                                     std::int64_t max_search_cells = kMaxGuidanceSearchCells);

  // The field of request k, or nullptr.
  const NavigationField* field(std::size_t request) const;
  std::size_t grid_count() const { return grids_.size(); }
  std::size_t field_count() const { return fields_.size(); }
  std::int64_t bytes() const;

 private:
  std::vector<std::unique_ptr<GuidanceGrid>> grids_;
  std::vector<std::unique_ptr<NavigationField>> fields_;
  std::vector<int> request_field_;  // per request: index into fields_, or -1
};

}  // namespace cmasim::planner
