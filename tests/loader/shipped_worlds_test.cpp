// Every world shipped in worlds/ (including worlds/scenarios/, which others fill) and the
// embedded default world load without errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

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
  EXPECT_GE(w->models[0].mesh, 0);  // the render mesh resolved against the project root
  EXPECT_TRUE(std::filesystem::exists(default_world_base_dir() + "/models/crazyflie2.yaml"));
  // Same seed, same world.
  Diagnostics diag2;
  const auto again = load_default_world({}, diag2);
  ASSERT_NE(again, nullptr);
  for (std::size_t i = 0; i < w->obstacles.size(); ++i)
    EXPECT_EQ(w->obstacles[i].p_WO, again->obstacles[i].p_WO);
}

}  // namespace
}  // namespace cmasim
