// Every world shipped in worlds/ (including worlds/scenarios/, which others fill) and the
// embedded default world load without errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cmasim/spec/embedded_files.hpp"
#include "test_util.hpp"

namespace cmasim {
namespace {

std::vector<std::string> shipped_worlds() {
  std::vector<std::string> files;
  const std::filesystem::path root = std::string(CMASIM_SOURCE_DIR) + "/worlds";
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ShippedWorlds, AllLoadWithoutErrors) {
  const auto files = shipped_worlds();
  EXPECT_GE(files.size(), 4u);
  for (const std::string& f : files) {
    Diagnostics diag;
    const auto w = load_world_file(f, {}, diag);
    EXPECT_NE(w, nullptr) << f << "\n" << test::dump(diag);
    EXPECT_FALSE(diag.has_errors()) << f;
  }
}

TEST(DefaultWorld, EmbeddedTextIsTheFile) {
  std::ifstream in(std::string(CMASIM_SOURCE_DIR) + "/worlds/default.yaml", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(default_world_text(), ss.str());
}

// Every embedded file is the file of the source tree, byte for byte, and a builtin model's mesh
// read from memory is the same mesh as read from disk.
TEST(EmbeddedFiles, AreTheFilesAndTheMeshesLoadAlike) {
  int meshes = 0;
  for (const EmbeddedFile& f : embedded_files()) {
    std::ifstream in(std::string(CMASIM_SOURCE_DIR) + "/" + std::string(f.path), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(f.text, ss.str()) << f.path;
    EXPECT_EQ(find_builtin_file("<builtin>/" + std::string(f.path)), &f);
    meshes += f.path.ends_with(".obj");
  }
  EXPECT_GE(meshes, 2);
  EXPECT_EQ(find_builtin_file("models/crazyflie2.yaml"), nullptr);  // only "<builtin>/" paths
  EXPECT_EQ(find_builtin_file("<builtin>/models/nosuch.obj"), nullptr);
  const std::string obstacle =
      "obstacles:\n  - {shape: mesh, file: MESH, scale: 0.5, position: [5, 5, 5], mass: 0}\n";
  auto load_mesh = [&](const std::string& file) {
    std::string yaml = "duration: 1\narena: {size: [10, 10, 10]}\n" + obstacle;
    yaml.replace(yaml.find("MESH"), 4, file);
    Diagnostics diag;
    auto w = test::load_text(yaml, diag);
    EXPECT_TRUE(w) << test::dump(diag);
    return w ? w->meshes.at(0) : MeshData{};
  };
  const MeshData a = load_mesh("<builtin>/models/meshes/quadrotor.obj");
  const MeshData b = load_mesh(std::string(CMASIM_SOURCE_DIR) + "/models/meshes/quadrotor.obj");
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_GT(a.triangles.size(), 10u);
}

TEST(DefaultWorld, Loads) {
  Diagnostics diag;
  const auto w = load_default_world({}, diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  EXPECT_TRUE(diag.all().empty()) << test::dump(diag);
  EXPECT_EQ(w->file, kDefaultWorldName);
  EXPECT_EQ(w->name, "room");
  EXPECT_EQ(w->seed, 7u);
  EXPECT_EQ(w->arena.size, Vec3(24, 18, 10));
  EXPECT_EQ(w->drones.size(), 5u);
  EXPECT_EQ(w->obstacles.size(), 20u);  // the paper's 3D room: 20 bouncing obstacles
  EXPECT_EQ(w->models.size(), 1u);
  // The render mesh comes from the binary itself, not from the source tree.
  ASSERT_GE(w->models[0].mesh, 0);
  EXPECT_EQ(w->meshes[w->models[0].mesh].path, "<builtin>/models/meshes/quadrotor.obj");
  EXPECT_GT(w->meshes[w->models[0].mesh].triangles.size(), 10u);
  EXPECT_EQ(default_world_base_dir(), "<builtin>");
  // Same seed, same world.
  Diagnostics diag2;
  const auto again = load_default_world({}, diag2);
  ASSERT_NE(again, nullptr);
  for (std::size_t i = 0; i < w->obstacles.size(); ++i)
    EXPECT_EQ(w->obstacles[i].p_WO, again->obstacles[i].p_WO);
}

}  // namespace
}  // namespace cmasim
