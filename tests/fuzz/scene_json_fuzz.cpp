// libFuzzer target for what `cmasim view` reads: scene.json (web/src/scene_json.cpp, the schema
// of what `cmasim run` writes) and, for inputs that start with "t," (a CSV header), the CSV
// readers of trajectory.csv and events.csv (web/src/recorded_tracks.cpp). Any bytes must either
// be accepted, with no problem and values the page can draw (finite, in range, every reference
// resolved), or be refused with located problems ("FILE:LINE:COL: error: ..." inside the input)
// that hold no control byte; never crash, hang, leak or allocate without bound.
// Run it through tools/fuzz.sh; docs/fuzzing.md.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "byte_reader.hpp"
#include "line_bytes.hpp"
#include "recorded_tracks.hpp"
#include "scene_json.hpp"

namespace {

using namespace cmasim::web;

[[noreturn]] void fail(const char* what, const std::vector<std::string>& problems) {
  std::fprintf(stderr, "scene_json_fuzz: %s\n", what);
  for (const std::string& p : problems) std::fprintf(stderr, "  %s\n", p.c_str());
  std::abort();
}

// Every problem names the file, a line and column inside the text, and holds no control byte.
void check_problems(std::string_view text, const std::string& name,
                    const std::vector<std::string>& problems) {
  const std::vector<std::size_t> line_bytes = cmasim::fuzz::line_bytes(text);
  for (const std::string& p : problems) {
    for (char c : p)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        fail("a control byte in a problem", problems);
    if (p.rfind(name + ":", 0) != 0) fail("a problem that does not name the file", problems);
    long line = 0, column = 0;
    if (std::sscanf(p.c_str() + name.size(), ":%ld:%ld: error: ", &line, &column) != 2)
      fail("a problem without LINE:COL", problems);
    if (line < 1 || static_cast<std::size_t>(line) > line_bytes.size())
      fail("a problem located past the last line", problems);
    if (column < 1 || static_cast<std::size_t>(column) > line_bytes[line - 1] + 1)
      fail("a problem located past the end of its line", problems);
  }
}

void check_scene(std::string_view text) {
  static const std::string kName = "fuzz/scene.json";
  ByteReader in(text);
  Scene scene;
  std::vector<std::string> problems;
  // A small bound on the values: the fuzzer reaches it, and stays fast.
  const bool ok = read_scene(in, kName, 4096, scene, problems);
  if (ok != problems.empty()) fail("accepted with problems, or refused without one", problems);
  check_problems(text, kName, problems);
  if (!ok) return;
  for (double a : scene.arena)
    if (!(a > 0.0 && a <= kMaxArenaSide)) fail("an arena side out of range", problems);
  if (!(scene.duration > 0.0) || !std::isfinite(scene.duration)) fail("a bad duration", problems);
  for (const SceneCommunity& c : scene.communities)
    for (double v : c.color)
      if (!(v >= 0.0 && v <= 1.0)) fail("a colour out of range", problems);
  for (const SceneDrone& d : scene.drones) {
    if (d.community < 0 || static_cast<std::size_t>(d.community) >= scene.communities.size())
      fail("a drone of no community", problems);
    if (!(d.radius > 0.0) || !std::isfinite(d.radius)) fail("a bad drone radius", problems);
  }
  for (const SceneObstacle& o : scene.obstacles) {
    const bool sized =
        (o.shape == "sphere" && o.radius > 0.0) ||
        (o.shape == "cylinder" && o.radius > 0.0 && o.height > 0.0) ||
        (o.shape == "box" && o.size[0] > 0.0 && o.size[1] > 0.0 && o.size[2] > 0.0) ||
        (o.shape == "mesh" && o.mesh >= 0 &&
         static_cast<std::size_t>(o.mesh) < scene.meshes.size());
    if (!sized) fail("an obstacle the page cannot draw", problems);
  }
  for (const SceneMesh& m : scene.meshes) {
    if (m.vertices.size() % 3 || m.triangles.size() % 3 || m.triangles.empty())
      fail("a mesh of partial vertices or triangles", problems);
    for (float v : m.vertices)
      if (!std::isfinite(v)) fail("a vertex that is not finite", problems);
    for (std::uint32_t k : m.triangles)
      if (k >= m.vertices.size() / 3) fail("a triangle of a missing vertex", problems);
  }
}

void check_csv(std::string_view text) {
  static const std::string kName = "fuzz/rows.csv";
  std::vector<std::string> problems;
  {
    ByteReader in(text);
    Track track;
    TrackPlan plan;
    plan.bodies = 3;
    plan.keep_every_s = 0.1;
    plan.max_frames = 64;
    plan.max_time = 100.0;
    read_track(in, kName, "drone", plan, track, problems);
    check_problems(text, kName, problems);
    if (problems.empty()) {
      if (track.t.size() > plan.max_frames) fail("more frames than the plan allows", problems);
      if (track.pos.size() != track.t.size() * 9 || track.quat.size() != track.t.size() * 12)
        fail("frames of the wrong size", problems);
      for (float v : track.pos)
        if (!std::isfinite(v) || std::fabs(v) > kMaxCoordinate)
          fail("a position out of range", problems);
    }
  }
  problems.clear();
  ByteReader in(text);
  std::vector<float> events;
  read_events(in, kName, 3, 3, 100.0, 256, events, problems);
  check_problems(text, kName, problems);
  if (events.size() > 4 * 256) fail("more contacts than allowed", problems);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (text.rfind("t,", 0) == 0)
    check_csv(text);
  else
    check_scene(text);
  return 0;
}
