// The export formats: TUM files (a tumbling body, the quaternion order), the MCAP writer's
// structure, the scene file, and `cmasim view`'s page and its bad-input errors. The MCAP file is
// also read back by an independent reader (mcap_reader_test.sh, node + @mcap/core).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "cmasim/export/mcap_exporter.hpp"
#include "cmasim/export/mcap_writer.hpp"
#include "cmasim/export/scene_file.hpp"
#include "cmasim/export/tum_exporter.hpp"
#include "cmasim/recording/run.hpp"
#include "cmasim/spec/world_loader.hpp"
#include "cmasim/web/replay.hpp"

namespace cmasim {
namespace {

namespace fs = std::filesystem;

const std::string kWorld = std::string(CMASIM_SOURCE_DIR) + "/tests/export/data/export_world.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("cmasim_export_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::unique_ptr<const WorldSpec> load(double duration = 0.0) {
  Diagnostics diag;
  LoadOptions o;
  if (duration > 0) o.duration = duration;
  auto spec = load_world_file(kWorld, o, diag);
  EXPECT_TRUE(spec) << [&] {
    std::ostringstream s;
    diag.print(s);
    return s.str();
  }();
  return spec;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(p));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

// A run of the export world with TUM and MCAP sinks, into `dir`.
RunResult run_with_exports(const WorldSpec& spec, const fs::path& dir,
                           exports::McapCompression c = exports::McapCompression::Zstd) {
  const OutputDir out = OutputDir::open(dir.string());
  exports::write_scene_file(out, spec);
  exports::TumExporter tum(spec, out);
  exports::McapExportOptions mo;
  mo.compression = c;
  exports::McapExporter mcap(spec, out, mo);
  RunOptions options;
  options.out = out;
  options.sinks = {&tum, &mcap};
  return run_world(spec, options);
}

TEST(Tum, OneFilePerBodyWithTheQuaternionScalarLastAndTheCsvsValues) {
  auto spec = load(1.0);
  ASSERT_TRUE(spec);
  const fs::path dir = fresh_dir("tum");
  run_with_exports(*spec, dir);
  EXPECT_EQ(exports::TumExporter::drone_file(*spec, 0), "drone_alpha_0.txt");
  EXPECT_EQ(exports::TumExporter::drone_file(*spec, 3), "drone_beta_3.txt");
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(fs::exists(dir / "tum" / exports::TumExporter::drone_file(*spec, i)));
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(fs::exists(dir / "tum" / exports::TumExporter::obstacle_file(i)));
  for (const auto& e : fs::directory_iterator(dir / "tum"))
    EXPECT_EQ(e.path().extension(), ".txt") << "left behind: " << e.path();

  // The tumbling box (obstacle 0): its TUM lines equal obstacles.csv's rows, w moved last.
  const auto rows = csv_rows(dir / "obstacles.csv");
  ASSERT_EQ(rows[0][8], "qw");
  std::ifstream tum(dir / "tum" / "obstacle_0.txt");
  std::string line;
  int n = 0;
  double max_dev = 0.0, min_abs_w = 1.0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r][1] != "0") continue;
    ASSERT_TRUE(std::getline(tum, line)) << "TUM file shorter than obstacles.csv";
    std::istringstream ls(line);
    double t, x, y, z, qx, qy, qz, qw;
    ASSERT_TRUE(ls >> t >> x >> y >> z >> qx >> qy >> qz >> qw) << line;
    std::string extra;
    EXPECT_FALSE(ls >> extra) << "8 fields per line: " << line;
    const auto v = [&](int c) { return std::stod(rows[r][static_cast<std::size_t>(c)]); };
    EXPECT_NEAR(t, v(0), 1e-9);
    max_dev = std::max({max_dev, std::abs(x - v(2)), std::abs(y - v(3)), std::abs(z - v(4))});
    max_dev = std::max({max_dev, std::abs(qw - v(8)), std::abs(qx - v(9)), std::abs(qy - v(10)),
                        std::abs(qz - v(11))});
    EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-6);
    min_abs_w = std::min(min_abs_w, std::abs(qw));
    ++n;
  }
  EXPECT_FALSE(std::getline(tum, line)) << "TUM file longer than obstacles.csv";
  EXPECT_EQ(n, 31);  // 1 s at 30 Hz, both ends
  EXPECT_LT(max_dev, 2e-9);
  // Far from identity, and not symmetric under a w-first/w-last mix-up: the test can fail.
  EXPECT_LT(min_abs_w, 0.95);
  // The first line is the world file's orientation: R = Rz(40) Ry(20) Rx(30) degrees.
  std::ifstream again(dir / "tum" / "obstacle_0.txt");
  std::getline(again, line);
  std::istringstream ls(line);
  double t, x, y, z, qx, qy, qz, qw;
  ls >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
  const double d = std::numbers::pi / 180.0;
  const Quat q = Eigen::AngleAxisd(40 * d, Vec3::UnitZ()) *
                 Eigen::AngleAxisd(20 * d, Vec3::UnitY()) *
                 Eigen::AngleAxisd(30 * d, Vec3::UnitX());
  EXPECT_NEAR(std::abs(q.w() * qw + q.x() * qx + q.y() * qy + q.z() * qz), 1.0, 1e-9)
      << "TUM gives " << qx << " " << qy << " " << qz << " " << qw;
  EXPECT_NEAR(x, 4.0, 1e-9);
}

// Issue 26: a community named "obstacle" gave drone 0 the file of obstacle 0; the run failed,
// yet tum/obstacle_0.txt kept its final name with the drone's poses in it.
TEST(Tum, ACommunityNamedObstacleKeepsItsOwnFiles) {
  const fs::path dir = fresh_dir("tum_names");
  std::string text = slurp(kWorld);
  const std::size_t at = text.find("{name: alpha,");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 12, "{name: obstacle");
  const std::string mesh = "file: ../../../models/meshes/crate.obj";
  const std::size_t m = text.find(mesh);
  ASSERT_NE(m, std::string::npos);
  text.replace(m, mesh.size(),
               "file: " + std::string(CMASIM_SOURCE_DIR) + "/models/meshes/crate.obj");
  const fs::path world = dir / "world.yaml";
  std::ofstream(world) << text;
  Diagnostics diag;
  LoadOptions o;
  o.duration = 1.0;
  const auto renamed = load_world_file(world.string(), o, diag);
  ASSERT_TRUE(renamed);
  const auto plain = load(1.0);
  ASSERT_TRUE(plain);
  run_with_exports(*renamed, dir / "renamed");
  run_with_exports(*plain, dir / "plain");
  EXPECT_EQ(exports::TumExporter::drone_file(*renamed, 0), "drone_obstacle_0.txt");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "renamed" / "tum")) {
    EXPECT_EQ(e.path().extension(), ".txt") << "left behind: " << e.path();
    ++files;
  }
  EXPECT_EQ(files, 8);  // 4 drones and 4 obstacles, none sharing a name
  // The obstacles' files hold the obstacles, as in the same world with its own names.
  for (int i = 0; i < 4; ++i) {
    const std::string f = exports::TumExporter::obstacle_file(i);
    EXPECT_EQ(slurp(dir / "renamed" / "tum" / f), slurp(dir / "plain" / "tum" / f)) << f;
  }
}

// Every file is written whole before any is renamed: a failure at the last body leaves every
// file .partial, none under a final name that looks complete.
TEST(Tum, AFailedFinishLeavesNoFileUnderItsFinalName) {
  auto spec = load(1.0);
  ASSERT_TRUE(spec);
  const fs::path dir = fresh_dir("tum_fail");
  const OutputDir out = OutputDir::open(dir.string());
  exports::TumExporter tum(*spec, out);
  const std::vector<DroneState> drones(spec->drones.size());
  const std::vector<ObstacleState> obstacles(spec->obstacles.size());
  RecordedFrame f;
  f.has_state = true;
  f.drones = drones;
  f.obstacles = obstacles;
  tum.write(f);
  const int last = static_cast<int>(spec->obstacles.size()) - 1;
  fs::remove(dir / "tum" / (exports::TumExporter::obstacle_file(last) + ".partial"));
  EXPECT_THROW(tum.finish(), std::runtime_error);
  for (const auto& e : fs::directory_iterator(dir / "tum"))
    EXPECT_EQ(e.path().extension(), ".partial") << "final name after a failure: " << e.path();
}

TEST(Csv, ColumnsNameTheirFrame) {
  auto spec = load(0.2);
  ASSERT_TRUE(spec);
  const fs::path dir = fresh_dir("columns");
  RunOptions options;
  options.out_dir = dir.string();
  run_world(*spec, options);
  const auto traj = csv_rows(dir / "trajectory.csv")[0];
  const auto obst = csv_rows(dir / "obstacles.csv")[0];
  EXPECT_EQ(traj[13], "wx_B");
  EXPECT_EQ(traj[15], "wz_B");
  EXPECT_EQ(obst[12], "wx_W");
  EXPECT_EQ(obst[14], "wz_W");
}

// Little-endian reads of the file's bytes.
std::uint64_t u64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i)
    v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}

TEST(McapWriter, MagicHeaderChunksSummaryAndFooter) {
  const fs::path dir = fresh_dir("writer");
  const std::string path = (dir / "w.mcap").string();
  for (auto c : {exports::McapCompression::None, exports::McapCompression::Zstd,
                 exports::McapCompression::Lz4}) {
    fs::remove(path);
    exports::McapWriterOptions o;
    o.compression = c;
    o.chunk_bytes = 4096;  // several chunks
    exports::McapWriter w(OutputDir::open(dir.string()), "w.mcap", o);
    const auto s = w.add_schema("s", "jsonschema", "{}");
    const auto a = w.add_channel(s, "/a", "json");
    const auto b = w.add_channel(s, "/b", "json");
    for (int i = 0; i < 1000; ++i) w.add_message(i % 3 ? a : b, 1000u * i, 1000u * i, "{\"v\":1}");
    EXPECT_TRUE(fs::exists(path + ".partial"));
    EXPECT_FALSE(fs::exists(path));
    w.finish();
    EXPECT_FALSE(fs::exists(path + ".partial"));
    EXPECT_EQ(w.message_count(), 1000u);
    EXPECT_EQ(w.message_count(a), 666u);
    EXPECT_EQ(w.message_count(b), 334u);
    EXPECT_GT(w.chunk_count(), 2u);
    const std::string f = slurp(path);
    const std::string magic("\x89MCAP0\r\n", 8);
    ASSERT_GT(f.size(), 64u);
    EXPECT_EQ(f.substr(0, 8), magic);
    EXPECT_EQ(f.substr(f.size() - 8), magic);
    // Footer: opcode 0x02, length 20, summary start and summary offset start inside the file.
    const std::size_t footer = f.size() - 8 - 29;
    EXPECT_EQ(static_cast<unsigned char>(f[footer]), 0x02);
    EXPECT_EQ(u64(f, footer + 1), 20u);
    const std::uint64_t summary = u64(f, footer + 9), offsets = u64(f, footer + 17);
    EXPECT_LT(summary, offsets);
    EXPECT_LT(offsets, footer);
    EXPECT_EQ(static_cast<unsigned char>(f[summary]), 0x03);       // the schema comes first
    EXPECT_EQ(static_cast<unsigned char>(f[offsets]), 0x0E);       // a summary offset
    EXPECT_EQ(static_cast<unsigned char>(f[summary - 13]), 0x0F);  // data end precedes it
    EXPECT_EQ(static_cast<unsigned char>(f[8]), 0x01);             // header after the magic
  }
}

// Without its writer thread (a run that is one job of a sweep's pool) the caller compresses and
// writes each chunk as it closes: the file must be the same, byte for byte.
TEST(McapWriter, WithoutItsThreadTheFileIsTheSame) {
  const fs::path dir = fresh_dir("writer_inline");
  for (auto c : {exports::McapCompression::None, exports::McapCompression::Zstd,
                 exports::McapCompression::Lz4}) {
    std::string bytes[2];
    for (const bool threaded : {true, false}) {
      exports::McapWriterOptions o;
      o.compression = c;
      o.chunk_bytes = 4096;  // several chunks
      o.threaded = threaded;
      exports::McapWriter w(OutputDir::open(dir.string()), "w.mcap", o);
      const auto s = w.add_schema("s", "jsonschema", "{}");
      const auto a = w.add_channel(s, "/a", "json");
      for (int i = 0; i < 1000; ++i)
        w.add_message(a, 1000u * i, 1000u * i, "{\"v\":" + std::to_string(i) + "}");
      w.finish();
      EXPECT_GT(w.chunk_count(), 2u);
      bytes[threaded] = slurp((dir / "w.mcap").string());
    }
    EXPECT_GT(bytes[0].size(), 1000u);
    EXPECT_EQ(bytes[0], bytes[1]);
  }
}

TEST(McapWriter, AnUnfinishedFileKeepsItsPartialName) {
  const fs::path dir = fresh_dir("partial");
  const std::string path = (dir / "w.mcap").string();
  {
    exports::McapWriter w(OutputDir::open(dir.string()), "w.mcap", {});
    w.add_channel(0, "/a", "json");
  }
  EXPECT_TRUE(fs::exists(path + ".partial"));
  EXPECT_FALSE(fs::exists(path));
}

TEST(ReplayPage, HoldsTheRunAndStaysSmall) {
  auto spec = load();
  ASSERT_TRUE(spec);
  const fs::path dir = fresh_dir("replay");
  run_with_exports(*spec, dir);
  const web::ReplayStats s = web::write_replay_page(dir.string());
  EXPECT_EQ(s.drones, 4);
  EXPECT_EQ(s.obstacles, 4);
  EXPECT_EQ(s.recorded_frames, 91);  // 3 s at 30 Hz
  EXPECT_EQ(s.frames, 91);           // <= 30 Hz: every frame kept
  const std::string page = slurp(dir / "replay.html");
  EXPECT_EQ(page.size(), s.bytes);
  EXPECT_NE(page.find("\"world\":\"export-check\""), std::string::npos);
  EXPECT_EQ(page.find("/*CMASIM_RUN_DATA*/"), std::string::npos);
  EXPECT_NE(page.find("three.js 0.187.0"), std::string::npos);
  // Self-contained: nothing fetched from anywhere.
  // (three.js itself mentions fetch(); the page's Content-Security-Policy forbids any request.)
  for (const char* bad : {"src=\"http", "href=\"http", "<link ", "<script src"})
    EXPECT_EQ(page.find(bad), std::string::npos) << bad;
  EXPECT_NE(page.find("content=\"default-src 'none';"), std::string::npos);
  // A lower rate keeps fewer frames, the last one included.
  web::ReplayOptions o;
  o.rate_hz = 4.0;
  EXPECT_EQ(web::write_replay_page(dir.string(), o).frames, 13);  // t = 0, 0.25, ..., 3
}

// The page's budget of numbers covers the scene, every contact and the frames: frames are
// thinned to fit, and the page says so; contacts are never dropped, so too many are refused.
TEST(ReplayPage, TheBudgetThinsFramesAndNeverDropsAContact) {
  auto spec = load();
  ASSERT_TRUE(spec);
  const fs::path dir = fresh_dir("budget");
  run_with_exports(*spec, dir);
  web::ReplayOptions o;
  o.max_samples = 6000;  // the scene (a mesh, 8 bodies) and about 40 of the 91 frames
  const web::ReplayStats s = web::write_replay_page(dir.string(), o);
  EXPECT_EQ(s.recorded_frames, 91);
  EXPECT_LT(s.frames, 91);
  EXPECT_GE(s.frames, 10);
  const std::string page = slurp(dir / "replay.html");
  EXPECT_NE(page.find("\"recorded_frames\":91"), std::string::npos);
  EXPECT_EQ(page.find("\"stride\":1,"), std::string::npos);  // thinned beyond the rate

  // 2000 contacts (8000 numbers) do not fit in 6000: refused, events.csv named, whether the
  // file's size says so first (rows of 30 bytes) or the count of its rows (rows of 18).
  for (const char* t : {"1.000000000", "1"}) {
    {
      std::ofstream e(dir / "events.csv", std::ios::binary);
      e << "t,kind,a,b\n";
      for (int i = 0; i < 2000; ++i) e << t << ",drone-arena,0,-1\n";
    }
    try {
      web::write_replay_page(dir.string(), o);
      ADD_FAILURE() << "a page that dropped contacts";
    } catch (const web::ReplayInputError& e) {
      ASSERT_EQ(e.problems().size(), 1u);
      EXPECT_NE(e.problems()[0].find("events.csv:"), std::string::npos) << e.problems()[0];
      EXPECT_NE(e.problems()[0].find("contacts are never dropped"), std::string::npos)
          << e.problems()[0];
    }
  }
  // With the default budget they all are on the page.
  EXPECT_EQ(web::write_replay_page(dir.string()).contacts, 2000);
}

std::vector<std::string> view_problems(const std::string& dir) {
  try {
    web::write_replay_page(dir);
  } catch (const web::ReplayInputError& e) {
    return e.problems();
  }
  return {};
}

TEST(ReplayPage, BadFoldersGetClearErrorsAndNoPage) {
  const fs::path none = fresh_dir("empty");
  auto p = view_problems(none.string());
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("no run here"), std::string::npos) << p[0];
  EXPECT_NE(view_problems((none / "missing").string())[0].find("not a directory"),
            std::string::npos);

  auto spec = load(0.5);
  ASSERT_TRUE(spec);
  const fs::path dir = fresh_dir("truncated");
  run_with_exports(*spec, dir);
  // Truncate trajectory.csv in the middle of a row.
  const std::string traj = slurp(dir / "trajectory.csv");
  { std::ofstream(dir / "trajectory.csv", std::ios::binary) << traj.substr(0, traj.size() / 2); }
  p = view_problems(dir.string());
  ASSERT_FALSE(p.empty());
  EXPECT_NE(p[0].find("trajectory.csv:"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find(": error: "), std::string::npos) << p[0];
  EXPECT_FALSE(fs::exists(dir / "replay.html"));
  // A number that is not one: file:line:col.
  std::string bad = traj;
  bad.replace(bad.find("\n0.0333") + 1, 6, "x.0333");
  { std::ofstream(dir / "trajectory.csv", std::ios::binary) << bad; }
  p = view_problems(dir.string());
  ASSERT_FALSE(p.empty());
  EXPECT_NE(p[0].find("expected a number in column 't'"), std::string::npos) << p[0];
  EXPECT_FALSE(fs::exists(dir / "replay.html"));

  // An unwritable folder (root can write anywhere: skip the check then).
  { std::ofstream(dir / "trajectory.csv", std::ios::binary) << traj; }
  if (::geteuid() != 0) {
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    p = view_problems(dir.string());
    fs::permissions(dir, fs::perms::owner_all);
    ASSERT_FALSE(p.empty());
    EXPECT_NE(p[0].find("replay.html: error"), std::string::npos) << p[0];
  }
  // A page that cannot take its final name (a directory is in the way; works as root too).
  fs::create_directory(dir / "replay.html");
  p = view_problems(dir.string());
  ASSERT_FALSE(p.empty());
  EXPECT_NE(p[0].find("replay.html: error"), std::string::npos) << p[0];
  fs::remove(dir / "replay.html");
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  EXPECT_TRUE(view_problems(dir.string()).empty());
  EXPECT_TRUE(fs::is_regular_file(dir / "replay.html"));
}

}  // namespace
}  // namespace cmasim
