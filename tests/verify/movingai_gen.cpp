// Generates the small Moving AI-format maps and scenarios in tests/data/movingai/. Maps are our
// own (rooms with doorways, seeded random blocks); optimal lengths come from the independent
// reference Dijkstra in dijkstra.hpp, not from grid2d::astar.
// Usage: movingai_gen OUTPUT_DIR          the small committed maps
//        movingai_gen --kinds OUTPUT_DIR  maps of the benchmark sets' kinds
//        (grid2d/map_generators):
//          maze512-32 (512x512, 32-wide corridors), random100-33 (100x100, 33% blocked) and
//          room256-16 (256x256, 16-cell rooms), each with NAME.map.scen (5 decimals, as the GPPC
//          2013 files) and NAME.map.float.scen (lengths accumulated in single precision, 8
//          decimals, as the older sets).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "cmasim/planner/grid2d/grid_search.hpp"
#include "cmasim/planner/grid2d/map_generators.hpp"
#include "cmasim/planner/grid2d/movingai.hpp"
#include "cmasim/planner/verify/protocol.hpp"
#include "dijkstra.hpp"

using cmasim::planner::grid2d::MovingAiMap;
using cmasim::planner::grid2d::MovingAiScenario;
using cmasim::planner::verify::Rng;

namespace {

MovingAiMap rooms(int w, int h) {
  MovingAiMap m{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
  auto set = [&](int x, int y) { m.blocked[static_cast<std::size_t>(y) * w + x] = 1; };
  for (int x = 0; x < w; ++x) set(x, h / 2);
  for (int y = 0; y < h; ++y) set(w / 3, y), set(2 * w / 3, y);
  // Doorways.
  for (const int x : {w / 6, w / 2, 5 * w / 6})
    m.blocked[static_cast<std::size_t>(h / 2) * w + x] = 0;
  for (const int y : {h / 4, 3 * h / 4}) {
    m.blocked[static_cast<std::size_t>(y) * w + w / 3] = 0;
    m.blocked[static_cast<std::size_t>(y) * w + 2 * w / 3] = 0;
  }
  return m;
}

MovingAiMap random_blocks(int w, int h, double density, std::uint64_t seed) {
  MovingAiMap m{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h, 0)};
  Rng rng(seed);
  for (auto& c : m.blocked) c = rng.uniform() < density ? 1 : 0;
  return m;
}

bool write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  return static_cast<bool>(f);
}

bool generate(const std::string& dir, const std::string& name, const MovingAiMap& map, int count,
              std::uint64_t seed) {
  Rng rng(seed);
  std::vector<MovingAiScenario> scen;
  const auto blocked = [&](int x, int y) { return map.is_blocked(x, y); };
  for (int tries = 0; static_cast<int>(scen.size()) < count && tries < 100000; ++tries) {
    MovingAiScenario s;
    s.map = name + ".map";
    s.map_width = map.width;
    s.map_height = map.height;
    s.start = {static_cast<int>(rng.next() % map.width), static_cast<int>(rng.next() % map.height)};
    s.goal = {static_cast<int>(rng.next() % map.width), static_cast<int>(rng.next() % map.height)};
    s.optimal = cmasim::test::reference_dijkstra(map.width, map.height, blocked, s.start.x,
                                                 s.start.y, s.goal.x, s.goal.y);
    if (s.optimal <= 0) continue;
    s.bucket = static_cast<int>(s.optimal / 4);
    scen.push_back(s);
  }
  std::string text = cmasim::planner::grid2d::format_movingai_map(map);
  // Use every passable and blocked character the format allows, to exercise the reader.
  std::size_t row = 0;
  for (std::size_t i = text.find("map\n") + 4; i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++row;
      continue;
    }
    if (text[i] == '.' && (i + row) % 17 == 0) text[i] = (row % 2) ? 'G' : 'S';
    if (text[i] == '@' && (i + row) % 5 == 0) text[i] = 'T';
  }
  return write(dir + "/" + name + ".map", text) &&
         write(dir + "/" + name + ".map.scen", cmasim::planner::grid2d::format_movingai_scen(scen));
}

namespace g2 = cmasim::planner::grid2d;

bool generate_kind(const std::string& dir, const std::string& name, const MovingAiMap& map,
                   int count, std::uint64_t seed) {
  std::vector<MovingAiScenario> scen = g2::generate_scenarios(map, count, name + ".map", seed),
                                single;
  g2::GridSearcher searcher(map.to_grid());
  const auto blocked = [&](int x, int y) { return map.is_blocked(x, y); };
  for (MovingAiScenario& s : scen) {
    s.optimal = cmasim::test::reference_dijkstra(map.width, map.height, blocked, s.start.x,
                                                 s.start.y, s.goal.x, s.goal.y);
    s.bucket = static_cast<int>(s.optimal / 4);
    MovingAiScenario f = s;
    searcher.astar(s.start, s.goal);
    f.optimal = g2::single_precision_length(searcher.cells());
    single.push_back(f);
  }
  return write(dir + "/" + name + ".map", g2::format_movingai_map(map)) &&
         write(dir + "/" + name + ".map.scen", g2::format_movingai_scen(scen, 5)) &&
         write(dir + "/" + name + ".map.float.scen", g2::format_movingai_scen(single, 8));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--kinds") {
    const std::string dir = argv[2];
    const bool ok =
        generate_kind(dir, "random100-33", g2::generate_random(100, 100, 0.33, 33), 490, 1) &&
        generate_kind(dir, "room256-16", g2::generate_rooms(256, 256, 16, 3, 0.5, 16), 470, 2) &&
        generate_kind(dir, "maze512-32", g2::generate_maze(512, 512, 32, 9), 500, 3);
    if (!ok) std::cerr << "movingai_gen: cannot write to " << dir << "\n";
    return ok ? 0 : 1;
  }
  if (argc != 2) {
    std::cerr << "usage: movingai_gen [--kinds] OUTPUT_DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  const bool ok = generate(dir, "rooms", rooms(36, 24), 30, 11) &&
                  generate(dir, "random20", random_blocks(40, 30, 0.20, 7), 40, 12) &&
                  generate(dir, "random35", random_blocks(48, 32, 0.35, 9), 40, 13);
  if (!ok) std::cerr << "movingai_gen: cannot write to " << dir << "\n";
  return ok ? 0 : 1;
}
