// `cmasim run`'s report end to end: runs the built executable (CMASIM_EXE, set by CMake) with an
// argv through posix_spawn and reads what it prints. A drone that touched the arena has crashed,
// so each community's line names its drone-arena contacts beside the other two kinds (issue 24).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace cmasim {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `cmasim ARGS...` with stdout and stderr in files of `dir`; returns the exit code.
int run_cmasim(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), CMASIM_EXE);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, CMASIM_EXE, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

TEST(CliRun, ReportsDroneArenaContactsPerCommunity) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("cmasim_cli_run_report_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const int code =
      run_cmasim(dir, {"run", std::string(CMASIM_SOURCE_DIR) + "/tests/data/flight/wall_crash.yaml",
                       "--out", out.string()});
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
