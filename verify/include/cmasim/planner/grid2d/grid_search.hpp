#pragma once
// Shortest paths on an occupancy grid between cell centres.
// A*: 8-connected, octile heuristic, no corner cutting (a diagonal move needs both cells it
// passes between free), the convention of the Moving AI benchmarks. Theta*: the same moves, plus
// any-angle shortcuts to a node's parent's parent when the straight segment is in line of sight.
// Lengths are in cell units times the cell size.
//
// GridSearcher is the fast form for many queries on one grid: it precomputes each cell's
// allowed moves once, keeps its per-cell search state across queries (a generation stamp marks
// what belongs to the current query, so nothing is cleared or allocated per query once the open
// list has grown to its working size), and uses an exact table of Euclidean distances. The free
// functions astar() / theta_star() build a searcher for one query. Both give exactly the results
// of the original one-shot implementation (same arithmetic, same expansion order).
#include <cstdint>
#include <vector>

#include "cmasim/planner/grid2d/occupancy_grid.hpp"

namespace cmasim::planner::grid2d {

// Which of two open nodes with the same f is expanded first.
enum class TieBreak : std::uint8_t { LargerG, SmallerG };

struct GridPath {
  bool found = false;
  double length = 0.0;         // [field units]
  std::vector<Cell> cells;     // start ... goal (A*: every cell; Theta*: turning points)
  std::vector<Vec2> points_F;  // the cells' centres
  int expanded = 0;            // nodes taken off the open list
};

// True if the segment between the two cell centres passes only through free cells, where
// passing exactly through a grid corner needs both cells beside the corner free (as a diagonal
// move does). Conservative: a segment with line of sight never enters a blocked cell.
bool line_of_sight(const OccupancyGrid& grid, const Cell& a, const Cell& b);

GridPath astar(const OccupancyGrid& grid, const Cell& start, const Cell& goal,
               TieBreak tie = TieBreak::LargerG);

GridPath theta_star(const OccupancyGrid& grid, const Cell& start, const Cell& goal,
                    TieBreak tie = TieBreak::LargerG);

// Octile distance between two cells in cell units: max + (sqrt2 - 1) min of |dx|, |dy|.
double octile(const Cell& a, const Cell& b);

class GridSearcher {
 public:
  // Copies what it needs from the grid; the grid may be destroyed afterwards.
  explicit GridSearcher(const OccupancyGrid& grid);

  // One query each; the result stays readable until the next query. Returns found().
  bool astar(const Cell& start, const Cell& goal, TieBreak tie = TieBreak::LargerG);
  bool theta_star(const Cell& start, const Cell& goal, TieBreak tie = TieBreak::LargerG);

  bool found() const { return found_; }
  double length() const { return length_; }  // [field units]
  int expanded() const { return expanded_; }
  const std::vector<Cell>& cells() const { return cells_; }  // start ... goal
  GridPath path() const;                                     // a copy, with points

  bool line_of_sight(const Cell& a, const Cell& b) const;

 private:
  struct Node {
    double g;
    std::int32_t parent;  // padded index
    std::uint32_t stamp;  // 2 gen: reached this query; 2 gen + 1: closed
  };
  struct OpenEntry {
    double f;
    double g;
    std::int32_t index;
  };
  template <bool kLargerG>
  struct Later;
  static constexpr int kBucketsPerUnit = 256;
  static constexpr long kRing = 1024;
  static long bucket_of(double f);
  void open_clear();
  template <class L>
  void open_push(const OpenEntry& e, const L& later);
  template <class L>
  bool open_pop(OpenEntry& out, const L& later);
  template <bool kAnyAngle, bool kLargerG>
  bool search(const Cell& start, const Cell& goal);
  void next_generation();
  void build_distance_table();
  bool padded_los(int ax, int ay, int bx, int by) const;
  double euclid(int dx, int dy) const;
  void finish(std::int32_t goal_index, bool any_angle);
  std::int32_t pad(int x, int y) const { return (y + 1) * stride_ + (x + 1); }

  int width_ = 0, height_ = 0, stride_ = 0;
  double cell_ = 1.0;
  Vec2 origin_F_ = Vec2::Zero();
  std::vector<std::uint8_t> blocked_;      // padded by one blocked cell on every side
  std::vector<std::int32_t> blocked_sum_;  // 2D prefix sums of blocked cells (unpadded)
  std::vector<std::uint8_t> moves_;        // per padded cell: bit k = move k allowed
  std::vector<Node> nodes_;
  std::vector<std::vector<OpenEntry>> ring_;  // kRing buckets, each a 4-ary heap
  std::vector<OpenEntry> overflow_;           // beyond the ring, a 4-ary heap
  std::size_t ring_count_ = 0;
  long current_ = 0;              // bucket number of the lowest bucket that may hold entries
  std::vector<double> distance_;  // hypot(dx, dy) for |dx| < width, |dy| < height, if small
  bool distance_built_ = false;
  std::uint32_t generation_ = 0;
  bool found_ = false;
  double length_ = 0.0;
  int expanded_ = 0;
  std::vector<Cell> cells_;
};

}  // namespace cmasim::planner::grid2d
