#pragma once
// Readers for the Moving AI grid benchmark formats (Sturtevant 2012).
// .map:  "type octile", "height H", "width W", "map", then H rows of W characters;
//        '.', 'G' and 'S' are passable; '@', 'O', 'T' (trees) and 'W' (water, not passable from
//        ground) are blocked; any other character is an error. Columns in messages count
//        characters (UTF-8), not bytes.
// .scen: "version 1", then per line, tab-separated: bucket, map, W, H, sx, sy, gx, gy, optimal.
// Coordinates are (column, row) with row 0 the first map row. The readers parse text already in
// memory; sizes are bounded before anything is allocated.
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/planner/grid2d/occupancy_grid.hpp"

namespace cmasim::planner::grid2d {

inline constexpr int kMaxMapSide = 8192;
inline constexpr std::size_t kMaxScenarios = 1'000'000;

// Where and why a file is malformed; format() gives "file:line:col: error: message", one line
// per problem. line/col/message are the first problem; `more` holds the others found in the
// same pass (bad map characters and row lengths are all reported, up to kMaxReportedProblems).
inline constexpr int kMaxReportedProblems = 20;
struct ParseError {
  std::string file;
  int line = 0;  // 1-based
  int col = 0;   // 1-based, in characters
  std::string message;
  struct Problem {
    int line = 0, col = 0;
    std::string message;
  };
  std::vector<Problem> more;
  int unreported = 0;  // problems beyond kMaxReportedProblems
  std::string format() const;
};

struct MovingAiMap {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> blocked;  // row-major, row 0 first
  bool is_blocked(int x, int y) const {
    return x < 0 || y < 0 || x >= width || y >= height ||
           blocked[static_cast<std::size_t>(y) * width + x] != 0;
  }
  // The map as a grid with unit cells; grid row y is map row y.
  OccupancyGrid to_grid() const;
};

struct MovingAiScenario {
  int bucket = 0;
  std::string map;
  int map_width = 0, map_height = 0;
  Cell start, goal;
  double optimal = 0.0;
  // The unit of the last digit the file prints its lengths with (5 decimals: 1e-5; the smallest
  // over the file's lines, so "12" in a file of 17-digit lengths is not given 0.5). A length is
  // as published when it lies within half of it (the rounding) plus a relative 1e-5 (the
  // single-precision accumulation of the older sets): see published_tolerance().
  double printed_unit = 0.0;
  int line = 0;  // line in the .scen file
};

// Each returns false and fills `error` on malformed input.
bool parse_movingai_map(std::string_view text, std::string_view file_name, MovingAiMap& out,
                        ParseError& error);
// When `map` is given, every scenario's size must match it and its cells be passable.
bool parse_movingai_scen(std::string_view text, std::string_view file_name, const MovingAiMap* map,
                         std::vector<MovingAiScenario>& out, ParseError& error);

inline constexpr double kPublishedRelativeTolerance = 1e-5;
// Half the printed unit plus kPublishedRelativeTolerance of the published length.
double published_tolerance(const MovingAiScenario& scenario);

// Writers, for generated test data. Lengths are written with `decimals` decimals (the current
// sets print 8, the GPPC 2013 files 5); a negative value writes 17 significant digits.
std::string format_movingai_map(const MovingAiMap& map);
std::string format_movingai_scen(const std::vector<MovingAiScenario>& scenarios, int decimals = -1);

}  // namespace cmasim::planner::grid2d
