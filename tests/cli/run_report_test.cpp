// `cmasim run`'s report end to end: runs the built executable (CMASIM_EXE, set by CMake) with an
// argv through posix_spawn and reads what it prints. A drone that touched the arena has crashed,
// so each community's line names its drone-arena contacts beside the other two kinds (issue 24).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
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
  // The run line in sensible significant figures (issue 25: it printed "25.9208 s simulated in
  // 0.680663 s (38.0818x real time)"): 3 for the simulated time, 2 for the wall time and factor.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      printed, m,
      std::regex(R"(^wall-crash: ([0-9.]+) s simulated in ([0-9.]+) s, ([0-9.]+)x real time, )"
                 R"(\d+ steps\n)")))
      << printed;
  const auto significant = [](const std::string& v) {
    std::string d;  // the digits without the point and the leading zeros
    for (char c : v)
      if (c != '.' && (c != '0' || !d.empty())) d += c;
    return d.size();
  };
  EXPECT_EQ(m[1].str(), "3.79");  // the run ends when both have arrived
  EXPECT_LE(significant(m[2].str()), 2u) << m[2];
  EXPECT_LE(significant(m[3].str()), 2u) << m[3];
  if (!testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace cmasim
