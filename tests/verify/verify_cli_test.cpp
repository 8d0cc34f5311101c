// `cmasim verify` end to end: runs the built executable (CMASIM_EXE, set by CMake) with an argv
// through posix_spawn, on tiny configurations, and checks its exit codes and output files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cmasim/render/png_io.hpp"
#include "spawn_to_files.hpp"

namespace cmasim {
namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

using test::slurp;

// A fresh, empty directory for one test, unique to this process (builds may run their tests
// at the same time); removed at the end unless the test failed, to look at.
class Scratch {
 public:
  explicit Scratch(const std::string& name)
      : dir_(fs::path(testing::TempDir()) /
             ("cmasim_verify_cli_" + name + "_" + std::to_string(getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ec;
    if (!testing::Test::HasFailure()) fs::remove_all(dir_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

// Runs `cmasim verify ARGS...`; stdout and stderr go to files in `dir`.
Result run_verify(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), "verify");
  Result r;
  int spawn_error = 0;
  r.exit_code = test::spawn_to_files(CMASIM_EXE, std::move(args), dir, &spawn_error);
  if (spawn_error != 0) {
    r.err = "posix_spawn failed: " + std::to_string(spawn_error);
    return r;
  }
  r.out = slurp(dir / "stdout.txt");
  r.err = slurp(dir / "stderr.txt");
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) v.push_back(l);
  return v;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> v;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, sep)) v.push_back(cell);
  if (!line.empty() && line.back() == sep) v.emplace_back();
  return v;
}

// A readable PNG of the expected width, not blank: at least `min_colors` distinct colours.
void expect_picture(const fs::path& p, int width, int min_height, std::size_t min_colors) {
  SCOPED_TRACE(p.string());
  ASSERT_TRUE(fs::exists(p));
  const render::RgbaImage img = render::read_png(p.string());
  EXPECT_EQ(img.width, width);
  EXPECT_GE(img.height, min_height);
  std::set<std::uint32_t> colors;
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4)
    colors.insert(img.rgba[i] << 16 | img.rgba[i + 1] << 8 | img.rgba[i + 2]);
  EXPECT_GE(colors.size(), min_colors);
}

const std::vector<std::string> kPlanners = {"cma",   "cma-raw",   "cma-paper", "cma-paper-raw",
                                            "astar", "thetastar", "optimum"};

TEST(VerifyCli, StudyWritesCsvTableAndPictures) {
  const Scratch scratch("study");
  const fs::path& d = scratch.dir();
  // 2 obstacle counts x 2 placements x 2 trials = 8 instances, 7 planners each.
  const Result r = run_verify(d, {"--out", (d / "out").string(), "--obstacles", "1..2",
                                  "--placements", "2", "--trials", "2", "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("verify: 2 obstacle(s) done, 8/8 instances"), std::string::npos) << r.err;

  const std::vector<std::string> csv = lines(slurp(d / "out/verify.csv"));
  ASSERT_FALSE(csv.empty());
  // The header docs/verify.md documents.
  EXPECT_EQ(csv[0],
            "obstacles,placement,trial,planner,length,reached,ticks,stall_ticks,contact_ticks,"
            "start_x_cm,start_y_cm,goal_x_cm,goal_y_cm");
  EXPECT_EQ(csv.size(), 1u + 8u * 7u);
  std::map<std::string, int> per_planner;
  std::set<std::string> keys;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::vector<std::string> c = split(csv[i], ',');
    ASSERT_EQ(c.size(), 13u) << csv[i];
    EXPECT_TRUE(c[0] == "1" || c[0] == "2") << csv[i];
    EXPECT_TRUE(c[1] == "0" || c[1] == "1") << csv[i];
    EXPECT_TRUE(c[2] == "0" || c[2] == "1") << csv[i];
    ++per_planner[c[3]];
    keys.insert(c[0] + "," + c[1] + "," + c[2] + "," + c[3]);
    // A path that arrived has a length no shorter than the straight line; else none.
    if (c[5] == "1") {
      const double dx = std::stod(c[11]) - std::stod(c[9]),
                   dy = std::stod(c[12]) - std::stod(c[10]);
      EXPECT_GE(std::stod(c[4]), std::hypot(dx, dy) - 1e-6) << csv[i];
    } else {
      EXPECT_EQ(c[4], "") << csv[i];
    }
  }
  EXPECT_EQ(keys.size(), 8u * 7u);  // each (instance, planner) once
  for (const std::string& p : kPlanners) EXPECT_EQ(per_planner[p], 8) << p;

  const std::string md = slurp(d / "out/verify.md");
  EXPECT_NE(md.find("| obstacles | planner | reached |"), std::string::npos);
  int table_rows = 0;
  for (const std::string& l : lines(md))
    table_rows += l.rfind("| 1 | ", 0) == 0 || l.rfind("| 2 | ", 0) == 0;
  EXPECT_EQ(table_rows, 2 * 7);  // one row per obstacle count and planner
  EXPECT_NE(md.find("## Acceptance"), std::string::npos);

  // 7 planners, ink, grid, white and the antialiasing-free markers: many distinct colours.
  expect_picture(d / "out/verify.png", 1400, 600, 10);
  expect_picture(d / "out/example.png", 1000, 700, 12);
  EXPECT_FALSE(fs::exists(d / "out/verify.png.tmp"));
}

TEST(VerifyCli, SameSeedSameBytes) {
  const Scratch scratch("determinism");
  const fs::path& d = scratch.dir();
  for (const char* sub : {"a", "b"}) {
    const Result r = run_verify(d, {"--out", (d / sub).string(), "--obstacles", "2", "--placements",
                                    "1", "--trials", "1", "--pairs", "random"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const char* f : {"verify.csv", "verify.md", "verify.png", "example.png"})
    EXPECT_EQ(slurp(d / "a" / f), slurp(d / "b" / f)) << f;
}

TEST(VerifyCli, Figure4WritesTableAndPicture) {
  const Scratch scratch("figure4");
  const fs::path& d = scratch.dir();
  const Result r = run_verify(d, {"--out", (d / "out").string(), "--figure4"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = slurp(d / "out/figure4.md");
  EXPECT_NE(md.find("| CMA rate [Hz] | step [cm] |"), std::string::npos);
  int rows = 0;
  for (const std::string& l : lines(md))
    rows += l.rfind("| 48 |", 0) == 0 || l.rfind("| 12 |", 0) == 0 || l.rfind("| 4.8 |", 0) == 0;
  EXPECT_EQ(rows, 3);  // the default rate and two coarser steps
  // The whole field and three zooms, stacked.
  expect_picture(d / "out/figure4.png", 1000, 2000, 10);
}

TEST(VerifyCli, MovingAiScenariosMatchAStar) {
  const Scratch scratch("movingai");
  const fs::path& d = scratch.dir();
  for (const char* name : {"rooms", "random20", "random35"}) {
    SCOPED_TRACE(name);
    const std::string map =
        std::string(CMASIM_SOURCE_DIR) + "/tests/data/movingai/" + name + ".map";
    const int scenarios = static_cast<int>(lines(slurp(map + ".scen")).size()) - 1;  // "version 1"
    ASSERT_GT(scenarios, 0);
    std::vector<std::string> args = {"--out",  (d / name).string(), "--map", map,
                                     "--scen", map + ".scen"};
    if (std::string(name) != "rooms") args.push_back("--no-cma");  // CMA once is enough
    const Result r = run_verify(d, args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string n = std::to_string(scenarios);
    EXPECT_NE(r.out.find("matches the published optimal length: " + n + "/" + n), std::string::npos)
        << r.out;
    // The tolerance used is stated.
    EXPECT_NE(r.out.find("Tolerance: half a unit of the last digit the file prints, plus 1e-05"),
              std::string::npos)
        << r.out;
    const std::vector<std::string> csv = lines(slurp(d / name / "movingai.csv"));
    ASSERT_EQ(static_cast<int>(csv.size()), scenarios + 1);
    EXPECT_EQ(csv[0],
              "line,start_x,start_y,goal_x,goal_y,optimal,tolerance,astar,astar_matches,thetastar,"
              "cma_end,cma_reached,cma_length,cma_time_s,cma_ticks,cma_stall_ticks,"
              "cma_best_remaining");
    const bool cma = std::string(name) == "rooms";
    for (std::size_t i = 1; i < csv.size(); ++i) {
      const std::vector<std::string> f = split(csv[i], ',');
      ASSERT_EQ(f.size(), 17u) << csv[i];
      EXPECT_EQ(f[8], "1") << csv[i];
      const std::set<std::string> ends = {"arrived", "wall", "stuck", "oscillating", "timeout"};
      if (cma) {
        EXPECT_TRUE(ends.count(f[10])) << csv[i];
        EXPECT_NE(f[10], "wall") << csv[i];  // cma never enters a blocked cell
        EXPECT_EQ(f[11] == "1", f[10] == "arrived") << csv[i];
      } else {
        EXPECT_EQ(f[10], "") << csv[i];
      }
    }
    if (cma) {
      EXPECT_NE(r.out.find("cma (kinematic, 1 cell = 1 m, blocked cells as unit boxes, point "
                           "vehicle):"),
                std::string::npos)
          << r.out;
      EXPECT_NE(r.out.find("runs by how they ended: arrived "), std::string::npos) << r.out;
      EXPECT_NE(r.out.find(" wall 0,"), std::string::npos) << r.out;
    }
    // Not a terminal: progress is one line per tenth at most, plus the header and the time.
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 12) << r.err;
    EXPECT_NE(r.err.find("verify: scenarios " + n + "/" + n), std::string::npos) << r.err;
  }
}

TEST(VerifyCli, BadArgumentsExitTwoWithAMessage) {
  const Scratch scratch("bad");
  const fs::path& d = scratch.dir();
  const std::string out = (d / "out").string();
  const std::string map = std::string(CMASIM_SOURCE_DIR) + "/tests/data/movingai/rooms.map";
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  // A map with an unknown character after a two-byte one: exit 2, the column in characters.
  const std::string bad_map = (d / "bad.map").string();
  {
    std::ofstream f(bad_map, std::ios::binary);
    f << "type octile\nheight 1\nwidth 4\nmap\n\xc3\xa9X..\n";
  }
  const std::vector<Case> cases = {
      {{"--map", bad_map, "--scen", map + ".scen"},
       bad_map + ":5:1: error: unknown map character U+00E9"},
      {{"--map", bad_map, "--scen", map + ".scen"},
       bad_map + ":5:2: error: unknown map character 'X'"},
      {{"--obstacles", "5..2"}, "--obstacles expects N or A..B"},
      {{"--pairs", "diagonal"}, "--pairs must be crossing or random"},
      {{"--map", (d / "missing.map").string(), "--scen", map + ".scen"}, "cannot read file"},
      {{"--map", map}, "--map and --scen go together"},
      {{"--map", map, "--scen", map + ".scen", "--cma", "fast"}, "--cma must be cma or cma-paper"},
      {{"--no-such-option"}, "no-such-option"},
      {{"--map", map, "--scen", map + ".scen", "--map-cell", "0"},
       "--map-cell: must be in (0, 1000] m, got 0"},
      // Every number is range-checked as it is parsed: NaN was the "not given" default once.
      {{"--clearance", "nan"}, "--clearance: must be a number in [0, 1e+06] cm, got 'nan'"},
      {{"--seed", "-1"}, "[0, 2^64 - 1]"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"--out", out};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result r = run_verify(d, args);
    EXPECT_EQ(r.exit_code, 2) << c.args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args[0] << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(out));  // nothing written for bad input
}

// Like run, render and stress: results already in --out are not overwritten without --force, with
// the same message; another mode's files in the same folder are not in the way.
TEST(VerifyCli, RefusesToOverwriteResultsWithoutForce) {
  const Scratch scratch("force");
  const fs::path& d = scratch.dir();
  const std::string out = (d / "out").string();
  const std::vector<std::string> tiny = {"--out",        out, "--obstacles", "1",
                                         "--placements", "1", "--trials",    "1"};
  ASSERT_EQ(run_verify(d, tiny).exit_code, 0);
  const std::string before = slurp(d / "out/verify.md");
  std::vector<std::string> other_seed = tiny;
  other_seed.insert(other_seed.end(), {"--seed", "9"});
  const Result again = run_verify(d, other_seed);
  EXPECT_EQ(again.exit_code, 2) << again.err;
  EXPECT_NE(again.err.find("cmasim: error: '" + out +
                           "' already holds results; pass --force to overwrite them"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(slurp(d / "out/verify.md"), before);  // untouched
  other_seed.push_back("--force");
  EXPECT_EQ(run_verify(d, other_seed).exit_code, 0);
  EXPECT_NE(slurp(d / "out/verify.md"), before);
  // Fig. 4 writes other files: the study's results beside them are no reason to refuse.
  EXPECT_EQ(run_verify(d, {"--out", out, "--figure4"}).exit_code, 0);
}

}  // namespace
}  // namespace cmasim
