// The readers behind `cmasim view` (web/src): scene.json against its schema, every problem at
// its line and column and all at once; the CSV records (quoted names with newlines and control
// bytes, bounded values, an empty file at line 1). Inputs from memory; the folder-level checks
// (sizes, links, FIFOs, the page's budget) are in export_test.cpp and hostile_view_test.sh.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "byte_reader.hpp"
#include "csv_reader.hpp"
#include "recorded_tracks.hpp"
#include "scene_json.hpp"

namespace cmasim::web {
namespace {

const std::string kMinimal =
    R"({"arena":{"size":[4,4,3]},"communities":[{"color":[0.1,0.2,0.3],"name":"a",)"
    R"("planner":"cma"}],"drones":[{"community":0,"goal":[3,3,1],"model":"m","radius":0.1,)"
    R"("start":[1,1,1]}],"duration":1,"format":"cmasim-scene","meshes":[],"obstacles":[)"
    R"({"radius":0.2,"shape":"sphere","static":false}],"record_rate":30,"seed":7,"version":1,)"
    R"("world":"w","world_file":"w.yaml"})";

std::vector<std::string> scene_problems(const std::string& text, Scene* out = nullptr,
                                        std::size_t max_values = 1000) {
  ByteReader in(text);
  Scene scene;
  std::vector<std::string> problems;
  const bool ok = read_scene(in, "scene.json", max_values, scene, problems);
  EXPECT_EQ(ok, problems.empty());
  if (out) *out = scene;
  return problems;
}

std::string with(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(SceneJson, ARunsSceneIsRead) {
  std::ifstream f(CMASIM_SOURCE_DIR "/tests/fuzz/view_seeds/scene_four_shapes.json");
  std::stringstream ss;
  ss << f.rdbuf();
  Scene scene;
  EXPECT_TRUE(scene_problems(ss.str(), &scene, 1'000'000).empty());
  EXPECT_EQ(scene.drones.size(), 4u);
  ASSERT_EQ(scene.obstacles.size(), 4u);
  EXPECT_EQ(scene.obstacles[0].shape, "box");
  EXPECT_EQ(scene.obstacles[3].shape, "mesh");
  EXPECT_LT(scene.obstacles[3].mesh, static_cast<long long>(scene.meshes.size()));
  EXPECT_EQ(scene.communities.size(), 2u);

  EXPECT_TRUE(scene_problems(kMinimal, &scene).empty());
  EXPECT_EQ(scene.seed, 7u);
  EXPECT_EQ(scene.arena[2], 3.0);
}

TEST(SceneJson, ProblemsAreLocatedWithTheirKeyPath) {
  // Column of the value: the byte offset of "[4,4]" plus 1.
  const std::string two = with(kMinimal, "[4,4,3]", "[4,4]");
  auto p = scene_problems(two);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "scene.json:1:" + std::to_string(two.find("[4,4]") + 1) +
                      ": error: arena.size: expected 3 items, got 2");

  const std::string colour = with(kMinimal, "[0.1,0.2,0.3]", "\"red\"");
  p = scene_problems(colour);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "scene.json:1:" + std::to_string(colour.find("\"red\"") + 1) +
                      ": error: communities[0].color: expected a list, got a string");

  // Lines count too (a scene.json pretty-printed by hand).
  p = scene_problems(with(kMinimal, "\"seed\":7", "\n\n  \"seed\":-7"));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "scene.json:3:10: error: seed: is -7, outside [0, 1.84467e+19]");

  // Syntax: where the parser stopped, nlohmann's own prefix left out.
  p = scene_problems(kMinimal.substr(0, 30));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("scene.json:1:30: error: not valid JSON: "), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("truncated?"), std::string::npos) << p[0];
  EXPECT_EQ(p[0].find("json.exception"), std::string::npos) << p[0];
}

TEST(SceneJson, EveryProblemAtOnce) {
  std::string s = with(kMinimal, "\"community\":0", "\"community\":99");
  s = with(s, "\"radius\":0.2,\"shape\":\"sphere\"", "\"shape\":\"box\"");
  s = with(s, "[4,4,3]", "[1e9,4,3]");
  s = with(s, "\"format\"", "\"extra\":{\"a\":[1,2]},\"format\"");
  s = with(s, "\"record_rate\":30,", "");
  s = with(s, "\"static\":false", "\"static\":0");
  const auto p = scene_problems(s);
  const std::vector<std::string> expected = {
      "arena.size[0]: is 1e+09, outside (0, 1e+06]",
      "unknown key 'extra'",
      "obstacles[0].static: expected true or false, got an integer",
      "obstacles[0]: a box needs 'size'",
      "missing key 'record_rate'",
      "drones[0].community: community 99 does not exist (1 communities)"};
  ASSERT_EQ(p.size(), expected.size()) << ::testing::PrintToString(p);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_NE(p[i].find(expected[i]), std::string::npos) << p[i];
}

TEST(SceneJson, ValuesAreBoundedWhileReading) {
  std::string vertices;
  for (int i = 0; i < 2000; ++i) vertices += "0,";
  const std::string big =
      with(kMinimal, "\"meshes\":[]",
           "\"meshes\":[{\"triangles\":[0,1,2],\"vertices\":[" + vertices + "0]}]");
  const auto p = scene_problems(big, nullptr, 1000);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("more than 1000 values"), std::string::npos) << p[0];
  // A triangle of a vertex that is not there.
  std::string tri = with(kMinimal, "\"meshes\":[]",
                         "\"meshes\":[{\"triangles\":[0,1,3],\"vertices\":[0,0,0,1,0,0,0,1,0]}]");
  const auto q = scene_problems(tri);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_NE(q[0].find("meshes[0]: vertex 3 does not exist (3 vertices)"), std::string::npos)
      << q[0];
}

TEST(SceneJson, ControlBytesNeverReachAMessage) {
  const auto p =
      scene_problems(with(kMinimal, "\"shape\":\"sphere\"", "\"shape\":\"\\u001b[31m\""));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("unknown shape '\\x1b[31m'"), std::string::npos) << p[0];
  for (const std::string& s : p) EXPECT_EQ(s.find('\x1b'), std::string::npos);
}

std::string header() {
  return "t,drone,community,x,y,z,qw,qx,qy,qz\n";
}
std::string row(const std::string& t, int id, const std::string& name, const std::string& x) {
  return t + "," + std::to_string(id) + "," + name + "," + x + ",1,1,1,0,0,0\n";
}

std::vector<std::string> track_problems(const std::string& text, int bodies, Track* out = nullptr) {
  ByteReader in(text);
  Track track;
  TrackPlan plan;
  plan.bodies = bodies;
  plan.max_frames = 100;
  plan.max_time = 10.0;
  std::vector<std::string> problems;
  read_track(in, "trajectory.csv", "drone", plan, track, problems);
  if (out) *out = track;
  return problems;
}

TEST(RecordedTracks, QuotedNamesMayHoldAnyByte) {
  // What trajectory_writer.cpp writes for a community named "x<newline>y<NUL><ESC>"q": quoted,
  // the quote doubled.
  const std::string name = std::string("\"x\ny") + '\0' + "\x1b\"\"q\"";
  Track t;
  const auto p = track_problems(header() + row("0", 0, name, "1") + row("0", 1, "b", "2") +
                                    row("0.5", 0, name, "1.5") + row("0.5", 1, "b", "2.5"),
                                2, &t);
  EXPECT_TRUE(p.empty()) << ::testing::PrintToString(p);
  EXPECT_EQ(t.recorded_frames, 2);
  ASSERT_EQ(t.pos.size(), 12u);
  EXPECT_EQ(t.pos[6], 1.5f);
}

TEST(RecordedTracks, ValuesAreBoundedAndLocated) {
  auto p = track_problems(header() + row("0", 0, "a", "1e308"), 1);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "trajectory.csv:2:7: error: column 'x' is 1e308, outside [-1e+07, 1e+07]");
  p = track_problems(header() + row("1e308", 0, "a", "1"), 1);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "trajectory.csv:2:1: error: column 't' is 1e308, outside [0, 10]");
  p = track_problems("", 1);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "trajectory.csv:1:1: error: empty file (no header line)");
  p = track_problems(header() + std::string(kMaxRecordBytes + 10, '\0'), 1);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("trajectory.csv:2:1: error: a line longer than 65536 bytes"),
            std::string::npos);
}

TEST(RecordedTracks, ContactsAreCheckedAndNeverDropped) {
  const std::string events = "t,kind,a,b\n0.1,drone-obstacle,0,0\n0.2,drone-arena,0,-1\n";
  std::vector<float> out;
  std::vector<std::string> p;
  {
    ByteReader in(events);
    read_events(in, "events.csv", 1, 1, 10.0, 10, out, p);
  }
  EXPECT_TRUE(p.empty()) << ::testing::PrintToString(p);
  EXPECT_EQ(out.size(), 8u);
  {
    ByteReader in(events);
    out.clear();
    read_events(in, "events.csv", 1, 1, 10.0, 1, out, p);
  }
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("events.csv:3:1: error: more than 1 contacts"), std::string::npos) << p[0];
  p.clear();
  {
    ByteReader in("t,kind,a,b\n0.1,drone-drone,0,1\n0.1,lava,0,0\n");
    read_events(in, "events.csv", 1, 1, 10.0, 10, out, p);
  }
  ASSERT_EQ(p.size(), 2u) << ::testing::PrintToString(p);
  EXPECT_EQ(p[0], "events.csv:2:19: error: column 'b' is 1, outside [0, 0]");
  EXPECT_EQ(p[1], "events.csv:3:5: error: unknown contact kind 'lava'");
}

}  // namespace
}  // namespace cmasim::web
