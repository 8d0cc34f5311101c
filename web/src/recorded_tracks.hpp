#pragma once
// The recorded CSV files of a run as the replay page holds them: trajectory.csv and
// obstacles.csv thinned to the kept frames, events.csv whole (a contact is never dropped).
// Every value is bounded (docs/replay.md), so nothing the page computes from them overflows.
#include <cstddef>
#include <string>
#include <vector>

#include "byte_reader.hpp"

namespace cmasim::web {

inline constexpr double kMaxQuaternionPart = 1.5;  // a unit quaternion's, with slack

// Rows of one body kind: per kept frame, each body's position and orientation (x, y, z, w).
struct Track {
  std::vector<float> t, pos, quat;
  int recorded_frames = 0;
};

struct TrackPlan {
  int bodies = 0;              // rows per frame (ids 0..bodies-1)
  double keep_every_s = 0.0;   // 1 / rate: at most one kept frame per this much simulated time
  int stride = 1;              // and at least this many recorded frames apart
  std::size_t max_frames = 0;  // kept frames at most (the page's budget): more is a problem
  double max_time = 0.0;       // t in [0, max_time]
};

// Reads trajectory.csv (id_column "drone") or obstacles.csv ("obstacle"): rows grouped by time,
// bodies 0..n-1 in order. The first and the last recorded frame are always kept.
void read_track(ByteReader& in, const std::string& path, const char* id_column,
                const TrackPlan& plan, Track& out, std::vector<std::string>& problems);

// Reads events.csv: per contact t, kind (0..4, in the order of ContactKind), a, b; a and b
// are checked against the drone and obstacle counts. More than max_events is a problem.
void read_events(ByteReader& in, const std::string& path, int drones, int obstacles,
                 double max_time, std::size_t max_events, std::vector<float>& out,
                 std::vector<std::string>& problems);

// The number of '\n' bytes left in `in` (an upper bound on its rows).
std::size_t count_lines(ByteReader& in);

}  // namespace cmasim::web
