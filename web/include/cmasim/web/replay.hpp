#pragma once
// The replay page: DIR/replay.html, one self-contained file (three.js, the player and the run's
// data inlined) that opens from file:// with no server and no network. Built from a run's
// output folder: scene.json (shapes, names, colours), trajectory.csv, obstacles.csv,
// events.csv and summary.json. See docs/replay.md.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cmasim::web {

// Bad input (no run in DIR, a truncated or malformed file, an unwritable DIR): every problem
// found, each "FILE:LINE:COL: error: ..." or "PATH: error: ...".
class ReplayInputError : public std::runtime_error {
 public:
  explicit ReplayInputError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

struct ReplayOptions {
  double rate_hz = 30.0;  // frames per second of simulated time kept on the page (at most)
  // Bound on the page's numbers, all inputs together (~8M floats = 43 MB of base64): the scene's,
  // every contact's (never dropped: too many is bad input), and the frames' (1 + 7 per body),
  // thinned to fit. scene.json is bounded at twice this many values (docs/replay.md).
  std::size_t max_samples = 8'000'000;
};

struct ReplayStats {
  std::string path;         // DIR/replay.html
  std::size_t bytes = 0;    // its size
  int frames = 0;           // frames on the page
  int recorded_frames = 0;  // frames in trajectory.csv / obstacles.csv
  int drones = 0, obstacles = 0, contacts = 0;
};

// Throws ReplayInputError.
ReplayStats write_replay_page(const std::string& dir, const ReplayOptions& options = {});

}  // namespace cmasim::web
