// `cmasim run`'s report end to end: runs the built executable (CMASIM_EXE, set by CMake) with an
// argv through posix_spawn and reads what it prints. A drone that touched the arena has crashed,
// so each community's line names its drone-arena contacts beside the other two kinds (issue 24).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "spawn_to_files.hpp"

namespace cmasim {
namespace {

namespace fs = std::filesystem;

using test::slurp;

TEST(CliRun, ReportsDroneArenaContactsPerCommunity) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("cmasim_cli_run_report_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const int code = test::spawn_to_files(
      CMASIM_EXE,
      {"run", std::string(CMASIM_SOURCE_DIR) + "/tests/data/flight/wall_crash.yaml", "--out",
       out.string()},
      dir);
  const std::string printed = slurp(dir / "stdout.txt");
  ASSERT_EQ(code, 0) << printed << slurp(dir / "stderr.txt");
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  const int arena = summary["communities"][0]["contacts"]["drone_arena"].get<int>();
  EXPECT_GT(arena, 0);
  EXPECT_NE(printed.find("  community crasher: all reached, drone-obstacle contacts 0, "
                         "drone-drone contacts 0, drone-arena contacts " +
                         std::to_string(arena) + "\n"),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("  community bystander: all reached, drone-obstacle contacts 0, "
                         "drone-drone contacts 0, drone-arena contacts 0\n"),
            std::string::npos)
      << printed;
  if (!testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace cmasim
