#include "recorded_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "csv_reader.hpp"
#include "printable.hpp"
#include "scene_json.hpp"

namespace cmasim::web {

void read_track(ByteReader& in, const std::string& path, const char* id_column,
                const TrackPlan& plan, Track& out, std::vector<std::string>& problems) {
  Csv csv(in, path, problems);
  if (!csv.header({"t", id_column, "x", "y", "z", "qw", "qx", "qy", "qz"})) return;
  const int ct = csv.column("t"), cid = csv.column(id_column), cx = csv.column("x"),
            cy = csv.column("y"), cz = csv.column("z"), cqw = csv.column("qw"),
            cqx = csv.column("qx"), cqy = csv.column("qy"), cqz = csv.column("qz");
  const int bodies = plan.bodies;
  double frame_t = -1.0, next_keep = -1.0;
  int expected_id = bodies;  // a new frame starts at id 0
  bool keep = false;
  int frame = -1, last_kept = -1;
  std::vector<float> last_pos(static_cast<std::size_t>(bodies) * 3),
      last_quat(static_cast<std::size_t>(bodies) * 4);
  double last_t = 0.0;
  const std::size_t before = problems.size();
  const auto quaternion = [&](int col) {
    return static_cast<float>(csv.number(col, -kMaxQuaternionPart, kMaxQuaternionPart));
  };
  const auto coordinate = [&](int col) {
    return static_cast<float>(csv.number(col, -kMaxCoordinate, kMaxCoordinate));
  };
  while (csv.row()) {
    const double t = csv.number(ct, 0.0, plan.max_time);
    const long long id = csv.integer(cid, 0, bodies - 1);
    if (problems.size() > before) return;
    if (expected_id == bodies) {
      if (id != 0) {
        csv.problem_at(cid, "expected " + std::string(id_column) + " 0 to start a frame");
        return;
      }
      if (frame >= 0 && !(t > frame_t)) {
        csv.problem_at(ct, "time goes backwards");
        return;
      }
      ++frame;
      frame_t = t;
      // Kept: the first frame, then one per 1 / rate_hz, at least `stride` frames apart.
      keep = frame == 0 || (t + 1e-9 >= next_keep && frame - last_kept >= plan.stride);
      if (keep) {
        if (out.t.size() + 1 >= plan.max_frames) {  // + 1: the last frame is kept too
          csv.problem(0,
                      "more frames than the page's budget allows (the file changed while "
                      "it was read?)");
          return;
        }
        last_kept = frame;
        // The next one at the next multiple of 1 / rate_hz (no drift from the record rate).
        next_keep = plan.keep_every_s > 0.0
                        ? (std::floor(t / plan.keep_every_s + 1e-6) + 1.0) * plan.keep_every_s
                        : t;
        out.t.push_back(static_cast<float>(t));
      }
      expected_id = 0;
    }
    if (id != expected_id || t != frame_t) {
      csv.problem_at(cid, "expected " + std::string(id_column) + " " + std::to_string(expected_id) +
                              " at t = " + shortest(frame_t));
      return;
    }
    const auto b = static_cast<std::size_t>(expected_id);
    float* p = &last_pos[b * 3];
    float* q = &last_quat[b * 4];
    p[0] = coordinate(cx);
    p[1] = coordinate(cy);
    p[2] = coordinate(cz);
    q[0] = quaternion(cqx);  // three.js order: x, y, z, w
    q[1] = quaternion(cqy);
    q[2] = quaternion(cqz);
    q[3] = quaternion(cqw);
    if (problems.size() > before) return;
    if (keep) {
      out.pos.insert(out.pos.end(), p, p + 3);
      out.quat.insert(out.quat.end(), q, q + 4);
    }
    last_t = t;
    ++expected_id;
  }
  if (problems.size() > before) return;
  if (frame >= 0 && expected_id != bodies) {
    csv.problem(0, "the last frame (t = " + shortest(frame_t) + ") has " +
                       std::to_string(expected_id) + " of " + std::to_string(bodies) + " rows");
    return;
  }
  out.recorded_frames = frame + 1;
  // The last recorded frame is always on the page (the run's end).
  if (frame >= 0 && !keep) {
    out.t.push_back(static_cast<float>(last_t));
    out.pos.insert(out.pos.end(), last_pos.begin(), last_pos.end());
    out.quat.insert(out.quat.end(), last_quat.begin(), last_quat.end());
  }
}

void read_events(ByteReader& in, const std::string& path, int drones, int obstacles,
                 double max_time, std::size_t max_events, std::vector<float>& out,
                 std::vector<std::string>& problems) {
  // In the order of ContactKind; a and b index drones or obstacles by kind (b = -1: the arena).
  struct Kind {
    const char* name;
    bool a_drone, b_drone, b_arena;
  };
  static constexpr Kind kKinds[] = {{"drone-obstacle", true, false, false},
                                    {"drone-drone", true, true, false},
                                    {"drone-arena", true, false, true},
                                    {"obstacle-obstacle", false, false, false},
                                    {"obstacle-arena", false, false, true}};
  Csv csv(in, path, problems);
  if (!csv.header({"t", "kind", "a", "b"})) return;
  const int ct = csv.column("t"), ck = csv.column("kind"), ca = csv.column("a"),
            cb = csv.column("b");
  std::size_t contacts = 0;
  while (csv.row()) {
    if (++contacts > max_events) {
      csv.problem(0, "more than " + std::to_string(max_events) +
                         " contacts: more than the page's budget of numbers holds with the "
                         "scene (contacts are never dropped; docs/replay.md)");
      return;
    }
    const std::string_view kind = csv.text(ck);
    const auto k =
        static_cast<std::size_t>(std::find_if(std::begin(kKinds), std::end(kKinds),
                                              [&](const Kind& x) { return kind == x.name; }) -
                                 std::begin(kKinds));
    const double t = csv.number(ct, 0.0, max_time);
    if (k == std::size(kKinds)) {
      csv.problem_at(ck, "unknown contact kind '" + printable(kind) + "'");
      continue;
    }
    const Kind& kk = kKinds[k];
    const long long a = csv.integer(ca, 0, (kk.a_drone ? drones : obstacles) - 1);
    const long long b = kk.b_arena ? csv.integer(cb, -1, -1)
                                   : csv.integer(cb, 0, (kk.b_drone ? drones : obstacles) - 1);
    out.push_back(static_cast<float>(t));
    out.push_back(static_cast<float>(k));
    out.push_back(static_cast<float>(a));
    out.push_back(static_cast<float>(b));
  }
}

std::size_t count_lines(ByteReader& in) {
  std::size_t n = 0;
  for (int c = in.peek(); c >= 0; c = in.peek()) {
    n += c == '\n';
    in.advance();
  }
  return n;
}

}  // namespace cmasim::web
