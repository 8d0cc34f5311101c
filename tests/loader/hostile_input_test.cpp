// Hostile inputs of issue 13 that need more than one file of tests/data/bad: generated bombs,
// placement extremes, meshes read once, and the loader's promises in docs/security.md.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "cmasim/spec/names.hpp"
#include "loader/mesh_loader.hpp"
#include "loader/yaml_parse.hpp"
#include "test_util.hpp"

namespace cmasim {
namespace {

namespace fs = std::filesystem;

bool any_error_contains(const Diagnostics& diag, const std::string& needle) {
  for (const Diagnostic& d : diag.all())
    if (d.severity == Severity::Error && d.message.find(needle) != std::string::npos) return true;
  return false;
}

// 16 MiB of `[1,1,1,...` is 8 million nodes: refused from the parser's events, before a tree of
// ~4 GB is built, and quickly.
TEST(HostileInput, NodeBombIsRefusedBeforeBuilding) {
  for (const std::string element : {"1,", "[],"}) {
    std::string text = "duration: 1\narena: {size: [4, 4, 4]}\nobstacles: [";
    while (text.size() + element.size() + 2 < loader::kMaxFileBytes) text += element;
    text += "1]\n";
    Diagnostics diag;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(test::load_text(text, diag), nullptr);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(any_error_contains(diag, "YAML nodes")) << test::dump(diag);
    EXPECT_LT(s, 30.0) << "element " << element;
  }
}

TEST(HostileInput, NamesAreOneSafePathComponent) {
  for (const std::string name : {"\"../../../../tmp/escaped\"", "..", ".", "\"a/b\"", "\"a\\0b\"",
                                 "\"x\\ty\"", "\"-rf\"", "\"\""}) {
    Diagnostics diag;
    EXPECT_EQ(test::load_text("name: " + name + "\nduration: 1\narena: {size: [4, 4, 4]}\n", diag),
              nullptr)
        << name;
    EXPECT_TRUE(test::has_error(diag, 1, 7, "the world's name")) << test::dump(diag);
  }
  Diagnostics diag;
  const auto ok =
      test::load_text("name: room-2_v1.5\nduration: 1\narena: {size: [4, 4, 4]}\n", diag);
  ASSERT_NE(ok, nullptr) << test::dump(diag);
  EXPECT_EQ(ok->name, "room-2_v1.5");
}

// One rule for every name (cmasim/spec/names.hpp): every control character class, direction
// overrides and bytes that are not UTF-8 are refused; other UTF-8 is a name.
TEST(HostileInput, NameRuleRefusesEveryControlClass) {
  for (int c = 0; c < 0x20; ++c)
    EXPECT_NE(name_problem(std::string("a") + static_cast<char>(c) + "b"), "") << c;
  for (const std::string& bad : std::vector<std::string>{
           "a\x7f", "a\xc2\x80", "a\xc2\x9b[2J", "a\xc2\x9f", "\xe2\x80\xae", "\xe2\x81\xa6",
           "\xe2\x80\x8f", "\xff", "a\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "a\xe2\x82",
           "a/b", "a\\b", ".", "..", "", std::string(65, 'n')})
    EXPECT_NE(name_problem(bad), "") << printable(bad);
  for (const std::string& good :
       std::vector<std::string>{"alpha", "a,b", "q\"uote", "\xce\xa9mega", "-x", "a b", "...",
                                std::string(64, 'n'), "\xf0\x9f\x9a\x81"})
    EXPECT_EQ(name_problem(good), "") << good;
  EXPECT_EQ(printable("a\x1b[2J\n\xc2\x9b\xff\xce\xa9"), "a\\x1b[2J\\x0a\\xc2\\x9b\\xff\xce\xa9");
}

// A diagnostic never carries a control byte to the terminal, whatever the file held.
TEST(HostileInput, DiagnosticsArePrintable) {
  Diagnostics diag;
  EXPECT_EQ(test::load_text("duration: 1\narena: {size: [4, 4, 4]}\n\"k\\e]0;x\\a\": 1\n", diag),
            nullptr);
  for (const Diagnostic& d : diag.all())
    for (const char c : format_diagnostic(d)) EXPECT_GE(static_cast<unsigned char>(c), 0x20);
  EXPECT_FALSE(diag.all().empty());
}

// The placement grid fits the region: a nearly empty 10 km cube takes its 1e5 tiny spheres.
TEST(HostileInput, SparseRandomBlockInAHugeRegionIsPlaced) {
  Diagnostics diag;
  const auto w = test::load_text(R"(
duration: 0.01
physics: {rate: 200}
record: {rate: 100}
arena: {size: [10000, 10000, 10000]}
obstacles:
  - random: {count: 100000, shape: sphere, radius: [0.001, 0.001]}
)",
                                 diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  EXPECT_EQ(w->obstacles.size(), 100000u);
}

// Dense: a region filled to the point of no room is refused, with a reason, in bounded time.
TEST(HostileInput, DenseRandomBlockFailsWithAReason) {
  Diagnostics diag;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(test::load_text(R"(
duration: 1
arena: {size: [2, 2, 2]}
obstacles:
  - random: {count: 5000, shape: sphere, radius: [0.1, 0.1]}
)",
                            diag),
            nullptr);
  EXPECT_TRUE(any_error_contains(diag, "random block")) << test::dump(diag);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
}

// Each mesh file is read once, whatever the number of scales it is used at: after the first
// read the file can vanish and further scales still load (from the one copy read).
TEST(HostileInput, MeshFileIsReadOnceForAllScales) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cmasim_mesh_once";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path obj = dir / "tri.obj";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::vector<MeshData> meshes;
  loader::MeshCache cache(meshes);
  std::string error;
  ASSERT_EQ(cache.get(obj.string(), 1.0, error), 0) << error;
  fs::remove(obj);
  EXPECT_EQ(cache.get(obj.string(), 2.0, error), 1) << error;
  EXPECT_EQ(cache.get(obj.string(), 3.0, error), 2) << error;
  ASSERT_EQ(meshes.size(), 3u);
  EXPECT_EQ(meshes[2].vertices[1].x(), 3.0);
  EXPECT_EQ(meshes[2].aabb_max.y(), 3.0);
  fs::remove_all(dir);
}

// Header counts are checked before assimp allocates: each format's lie is caught from the file.
TEST(HostileInput, MeshHeadersAreBoundedBeforeLoading) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cmasim_mesh_headers";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto refused = [&](const std::string& name, const std::string& body,
                           const std::string& needle) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << body;
    MeshData m;
    const std::string e = loader::read_mesh(p.string(), 1.0, m);
    EXPECT_NE(e.find(needle), std::string::npos) << name << ": " << e;
  };
  refused("ascii.ply",
          "ply\nformat ascii 1.0\nelement vertex 7000000\nproperty float x\nend_header\n",
          "declares 7000000 vertices");
  refused("faces.ply",
          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nelement face 3000000\n"
          "end_header\n",
          "declares 3000000 faces");
  refused("noheader.ply", "ply\nformat ascii 1.0\n", "no valid PLY header");
  refused("short.stl", "tiny", "shorter than its 84-byte header");
  std::string big_dae = "<COLLADA><float_array count=\"999999999\"/></COLLADA>";
  refused("big.dae", big_dae, "declares 999999999 values");
  refused("x.glb", "glTF", "unsupported mesh format");
  refused("fifo_dir", "", "unsupported mesh format");
  // Polygons count as their triangles.
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::string face = "f";
  for (int i = 0; i < 1000; ++i) face += " 1";
  face += "\n";
  for (int i = 0; i < 2100; ++i) obj += face;
  refused("poly.obj", obj, "triangles, more than the 2000000 allowed");
  fs::remove_all(dir);
}

// Paths that are not files get a precise reason, and a FIFO is never opened (it would block).
TEST(HostileInput, NonFilesAreNamedPrecisely) {
  const fs::path dir = fs::path(::testing::TempDir()) / "cmasim_nonfiles";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string fifo = (dir / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto reason = [](const std::string& path) {
    std::string error;
    EXPECT_FALSE(loader::read_text_file(path, error).has_value()) << path;
    return error;
  };
  EXPECT_NE(reason(dir.string()).find("is a directory"), std::string::npos);
  EXPECT_NE(reason(fifo).find("is a FIFO"), std::string::npos);
  EXPECT_NE(reason("/dev/zero").find("is a device"), std::string::npos);
  EXPECT_NE(reason((dir / "missing.yaml").string()).find("not found"), std::string::npos);
  EXPECT_NE(reason("").find("empty file name"), std::string::npos);
  fs::remove_all(dir);
}

// Two explicitly placed obstacles that overlap get a warning at the first one's position.
TEST(HostileInput, OverlappingObstaclesAreWarnedAbout) {
  Diagnostics diag;
  const auto w = test::load_text(R"(duration: 1
arena: {size: [10, 10, 10]}
obstacles:
  - {shape: sphere, radius: 1, position: [5, 5, 5]}
  - {shape: sphere, radius: 1, position: [5.5, 5, 5]}
  - {shape: box, size: [1, 1, 1], position: [8, 8, 8]}
)",
                                 diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  int warnings = 0;
  for (const Diagnostic& d : diag.all())
    if (d.severity == Severity::Warning &&
        d.message.find("overlaps the one at") != std::string::npos) {
      ++warnings;
      EXPECT_EQ(d.loc.line, 5);
    }
  EXPECT_EQ(warnings, 1) << test::dump(diag);
}

}  // namespace
}  // namespace cmasim
