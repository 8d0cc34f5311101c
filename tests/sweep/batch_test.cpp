// The scale-out pieces without a cluster: shard choice from Slurm's environment, array lists,
// argv spawning without a shell, and the job-array script.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "cmasim/batch/backends.hpp"
#include "cmasim/batch/process.hpp"
#include "cmasim/batch/shards.hpp"

namespace cmasim::batch {
namespace {

EnvLookup env(std::map<std::string, std::string> m) {
  return [m = std::move(m)](const char* k) -> const char* {
    auto it = m.find(k);
    return it == m.end() ? nullptr : it->second.c_str();
  };
}

TEST(Shards, ExplicitShardWinsOverTheEnvironment) {
  std::string err;
  auto c = choose_shard("2/5", 0, env({{"SLURM_ARRAY_TASK_ID", "7"}}), err);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->index, 2);
  EXPECT_EQ(c->count, 5);
  EXPECT_FALSE(choose_shard("0/5", 0, env({}), err));
  EXPECT_FALSE(choose_shard("6/5", 0, env({}), err));
  EXPECT_FALSE(choose_shard("1/x", 0, env({}), err));
}

TEST(Shards, ComeFromTheArrayTaskId) {
  std::string err;
  // A whole array, 1-based as in many scripts: --array=1-8.
  auto c = choose_shard("", 0,
                        env({{"SLURM_ARRAY_TASK_ID", "3"},
                             {"SLURM_ARRAY_TASK_COUNT", "8"},
                             {"SLURM_ARRAY_TASK_MIN", "1"},
                             {"SLURM_ARRAY_TASK_MAX", "8"}}),
                        err);
  ASSERT_TRUE(c) << err;
  EXPECT_EQ(c->index, 3);
  EXPECT_EQ(c->count, 8);
  // A resubmitted subset (--array=3,17) is not contiguous: the count must be given.
  const auto subset = env({{"SLURM_ARRAY_TASK_ID", "17"},
                           {"SLURM_ARRAY_TASK_COUNT", "2"},
                           {"SLURM_ARRAY_TASK_MIN", "3"},
                           {"SLURM_ARRAY_TASK_MAX", "17"}});
  EXPECT_FALSE(choose_shard("", 0, subset, err));
  c = choose_shard("", 24, subset, err);
  ASSERT_TRUE(c) << err;
  EXPECT_EQ(c->index, 18);
  EXPECT_EQ(c->count, 24);
  EXPECT_FALSE(choose_shard("", 10, subset, err));  // 17 is outside 0-9
  // Outside Slurm: the whole campaign, unless --shards claims an array.
  c = choose_shard("", 0, env({}), err);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->count, 1);
  EXPECT_FALSE(choose_shard("", 4, env({}), err));
}

TEST(Shards, ArrayListsUseSlurmSyntax) {
  EXPECT_EQ(format_array_list({17, 3}), "3,17");
  EXPECT_EQ(format_array_list({0, 1, 2, 3, 9, 5, 4}), "0-5,9");
  EXPECT_EQ(format_array_list({4, 5}), "4,5");
  EXPECT_EQ(parse_array_list("3,17", 20), (std::vector<int>{3, 17}));
  EXPECT_EQ(parse_array_list("0-2,9", 10), (std::vector<int>{0, 1, 2, 9}));
  EXPECT_FALSE(parse_array_list("3,17", 10));
  EXPECT_FALSE(parse_array_list("3,", 10));
  EXPECT_FALSE(parse_array_list("a", 10));
}

TEST(Process, ArgumentsReachTheProgramUntouched) {
  const std::vector<std::string> argv = {"printf", "%s|", "a b", "it's", "$(rm -rf /)", "*"};
  const ProcessResult r = run_process(argv);
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.out, "a b|it's|$(rm -rf /)|*|");
  EXPECT_THROW(run_process({"/nonexistent/program"}), std::runtime_error);
  EXPECT_EQ(run_process({"sh", "-c", "exit 3"}).exit_code(), 3);
  EXPECT_EQ(shell_line({"cmasim", "a b", "it's"}), "cmasim 'a b' 'it'\\''s'");
}

TEST(Slurm, ArrayScriptCarriesTheOptionsAndQuotesEveryArgument) {
  ShardedJob job;
  job.kind = "sweep";
  job.dir = "/scratch/out";
  job.shards = 24;
  job.slurm_task_argv = {"/opt/cmasim", "sweep", "/home/u/my spec.yaml", "--shards", "24"};
  SlurmOptions o;
  o.partition = "short";
  o.time = "01:00:00";
  o.cpus_per_task = 4;
  o.array_limit = 5;
  const std::string s = slurm_array_script(job, o);
  EXPECT_NE(s.find("#SBATCH --array=0-23%5\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --partition=short\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --time=01:00:00\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --cpus-per-task=4\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --output=/scratch/out/slurm/logs/%A_%a.out\n"), std::string::npos);
  EXPECT_NE(s.find("exec /opt/cmasim sweep '/home/u/my spec.yaml' --shards 24\n"),
            std::string::npos)
      << s;
  o.partition = "a b";
  EXPECT_THROW(slurm_array_script(job, o), std::invalid_argument);
}

TEST(Slurm, APercentInTheOutputFolderIsNotAFilenamePattern) {
  ShardedJob job;
  job.kind = "sweep";
  job.dir = "/scratch/o%j%u";  // sbatch would make these the job id and the user name
  job.shards = 2;
  job.slurm_task_argv = {"/opt/cmasim", "sweep"};
  job.merge_argv = {"/opt/cmasim", "sweep", "--merge"};
  const SlurmOptions o;
  EXPECT_NE(
      slurm_array_script(job, o).find("#SBATCH --output=/scratch/o%%j%%u/slurm/logs/%A_%a.out\n"),
      std::string::npos);
  EXPECT_NE(slurm_merge_script(job, o).find(
                "#SBATCH --output=/scratch/o%%j%%u/slurm/logs/merge_%j.out\n"),
            std::string::npos);
}

// sbatch ends an #SBATCH line at a '#': a folder with one would put the logs elsewhere.
TEST(Slurm, AHashInTheOutputFolderIsRefused) {
  ShardedJob job;
  job.kind = "sweep";
  job.dir = "/scratch/o{#}";
  job.shards = 2;
  job.slurm_task_argv = {"/opt/cmasim", "sweep"};
  job.merge_argv = {"/opt/cmasim", "sweep", "--merge"};
  const SlurmOptions o;
  EXPECT_THROW(slurm_array_script(job, o), std::invalid_argument);
  EXPECT_THROW(slurm_merge_script(job, o), std::invalid_argument);
}

TEST(Slurm, ControlCharactersNeverReachTheScript) {
  ShardedJob job;
  job.kind = "sweep";
  job.dir = "/scratch/out";
  job.shards = 2;
  job.slurm_task_argv = {"/opt/cmasim", "sweep", "/s.yaml"};
  SlurmOptions o;
  // A newline would end the comment line that lists them: the rest would run in every task.
  o.sbatch_args = {"--comment=x\ntouch /tmp/PWNED"};
  EXPECT_THROW(slurm_array_script(job, o), std::invalid_argument);
  o.sbatch_args = {"--comment=a\x1b[2J"};
  EXPECT_THROW(slurm_array_script(job, o), std::invalid_argument);
  o.sbatch_args = {};
  o.time = "01:00:00\x0b";
  EXPECT_THROW(slurm_array_script(job, o), std::invalid_argument);
  o.time = "";
  job.dir = "/scratch/o\x01ut";
  EXPECT_THROW(slurm_array_script(job, o), std::invalid_argument);
  // Quotes and $( ) are ordinary bytes: the script is still its comments and one exec line.
  job.dir = "/scratch/out";
  o.sbatch_args = {"--comment=it's $(touch /tmp/PWNED); `x`"};
  std::istringstream lines(slurm_array_script(job, o));
  int execs = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("exec ", 0) == 0)
      ++execs;
    else
      EXPECT_EQ(line[0], '#') << line;
  }
  EXPECT_EQ(execs, 1);
}

TEST(Process, PrintableEscapesEveryByteThatIsNotPrintableAscii) {
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  const std::string p = printable(all);
  EXPECT_FALSE(has_control_byte(p));
  for (const char c : p) EXPECT_LT(static_cast<unsigned char>(c), 0x80);
  EXPECT_EQ(printable("a\nb\\c\x7f"), "a\\x0ab\\x5cc\\x7f");
  EXPECT_TRUE(has_control_byte("x\ty"));
  EXPECT_FALSE(has_control_byte("plain $(x) 'y' \xc3\xa9"));
}

TEST(Parallel, EveryPathReachesTheShardLiterallyThroughTheJobFile) {
  ShardedJob job;
  job.kind = "sweep";
  job.shards = 3;
  // GNU parallel would expand any of these in a command template, and run the Perl.
  const std::string out = "/o{}{.}{/}{#}{%}{1}{=system(\"touch PWNED\")=}'\n$(x)";
  job.parallel_task_argv = {"/opt/cmasim", "sweep", "/s{}.yaml", "--out", out};
  const std::string file = parallel_job_file(job);
  std::vector<std::string> records;
  for (std::size_t at = 0; at < file.size();) {
    const std::size_t end = file.find('\0', at);
    ASSERT_NE(end, std::string::npos) << "every record ends with a NUL";
    records.push_back(file.substr(at, end - at));
    at = end + 1;
  }
  ASSERT_EQ(records.size(), 3u);
  for (int k = 1; k <= 3; ++k) {
    // What /bin/sh makes of the record is the argv, byte for byte.
    const std::string rec = records[k - 1];
    EXPECT_EQ(rec.rfind("exec ", 0), 0u) << rec;
    const ProcessResult r =
        run_process({"/bin/sh", "-c", "set -- " + rec.substr(5) + "; printf '%s|' \"$@\""});
    EXPECT_TRUE(r.ok()) << r.describe() << r.err;
    EXPECT_EQ(r.out,
              "/opt/cmasim|sweep|/s{}.yaml|--out|" + out + "|--shard|" + std::to_string(k) + "/3|");
  }
  job.parallel_task_argv.push_back(std::string("a\0b", 3));
  EXPECT_THROW(parallel_job_file(job), std::invalid_argument);
}

}  // namespace
}  // namespace cmasim::batch
