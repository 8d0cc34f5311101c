// Shard files as hostile bytes (sweep/src/shard_file.cpp): the split bounded by the sweep's
// size, every key checked and located, every record checked against the sweep; the merge's
// bounded list of missing shards; sweep.csv's quoting; and the fd-relative reads and copies of
// outdir/read_at.hpp (FIFOs, links, holes). tests/loader/hostile_merge_test.sh runs the same
// cases through the CLI.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>

#include "cell_id.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/outdir/read_at.hpp"
#include "cmasim/sweep/sweep.hpp"
#include "helpers.hpp"
#include "records.hpp"
#include "shard_file.hpp"

namespace cmasim::sweep {
namespace {

namespace fs = std::filesystem;
using testing::all_messages;
using testing::scratch;

const Manifest kSweep{"s.yaml", "0123456789abcdef", 2, {"planner.type"}, {"success"}};

Json record(int index, const std::string& type, std::uint64_t seed) {
  Json r;
  r["index"] = index;
  r["hash"] = cell_hash("tiny.yaml", {{"planner.type", type}}, seed);
  r["input"] = "0000000000000000";
  r["world"] = "tiny.yaml";
  r["values"] = {type};
  r["seed"] = seed;
  r["status"] = "ok";
  r["error"] = "";
  r["derived"] = nullptr;
  r["summary"] = nullptr;
  r["run_wall_time"] = 0.5;
  return r;
}

// Shard K/N of kSweep (runs 0 and 1: cma and straight, seed 1), complete.
Json shard(int k, int n) {
  Json j;
  j["format"] = kShardFormat;
  j["spec"] = kSweep.spec;
  j["fingerprint"] = kSweep.fingerprint;
  j["shard"] = {{"index", k}, {"count", n}};
  j["runs_total"] = kSweep.runs;
  j["runs_in_shard"] = runs_in_shard(kSweep.runs, k, n);
  j["complete"] = true;
  j["parameters"] = kSweep.parameters;
  j["metrics"] = kSweep.metrics;
  j["results"] = Json::array();
  for (int i = 0; i < kSweep.runs; ++i)
    if (i % n == k - 1) j["results"].push_back(record(i, i == 0 ? "cma" : "straight", 1));
  return j;
}

// The errors of parsing `j` written one key a line (dump(1)), as "line:col: message" lines.
std::string errors_of(const Json& j, const Manifest* expect = &kSweep) {
  Diagnostics d;
  const std::string text = j.dump(1);
  const auto s = parse_shard(text, "f.json", expect, d);
  EXPECT_EQ(s.has_value(), !d.has_errors()) << all_messages(d);
  return all_messages(d);
}

TEST(ShardFile, ARealShardParses) {
  Diagnostics d;
  const auto s = parse_shard(shard(1, 1).dump(), "f.json", &kSweep, d);
  ASSERT_TRUE(s) << all_messages(d);
  EXPECT_EQ(s->results.size(), 2u);
  EXPECT_EQ(s->count, 1);
  EXPECT_TRUE(s->complete);
}

TEST(ShardFile, TheSplitIsBoundedBeforeAnythingIsAllocated) {
  for (const Json& count : {Json(2000000000), Json(30000000), Json(0), Json(-1), Json(1.5)}) {
    Json j = shard(1, 2);
    j["shard"]["count"] = count;
    EXPECT_NE(errors_of(j).find("f.json:5:2: error: shard \"count\" must be a whole number in "
                                "[1, 1000000]"),
              std::string::npos)
        << count << ": " << errors_of(j);
  }
  Json j = shard(1, 2);
  j["runs_total"] = 1e20;
  EXPECT_NE(errors_of(j).find("\"runs_total\" must be a whole number in [0, 1000000]"),
            std::string::npos);
}

TEST(ShardFile, AMissingKeyIsNamedAtItsRecord) {
  for (const char* key : {"index", "hash", "values", "seed", "status", "summary", "derived"}) {
    Json j = shard(1, 1);
    j["results"][1].erase(key);
    const std::string e = errors_of(j);
    // The second record opens on line 34 (one key a line, indented one space per level).
    EXPECT_NE(e.find("f.json:34:3: error: record 1: missing key \"" + std::string(key) + "\""),
              std::string::npos)
        << key << ": " << e;
  }
  for (const char* key : {"shard", "results", "complete", "parameters", "fingerprint"}) {
    Json j = shard(1, 1);
    j.erase(key);
    EXPECT_NE(errors_of(j).find("missing key \"" + std::string(key) + "\""), std::string::npos)
        << key << ": " << errors_of(j);
  }
}

TEST(ShardFile, EveryRecordIsCheckedAgainstTheSweep) {
  const auto with = [](const char* key, const Json& v) {
    Json j = shard(1, 1);
    j["results"][0][key] = v;
    return errors_of(j);
  };
  // At the key's own line (record 0 opens on line 19; "index" is its first key).
  EXPECT_NE(with("index", 1e20).find("f.json:20:4: error: record 0: \"index\" must be a whole"),
            std::string::npos)
      << with("index", 1e20);
  EXPECT_NE(with("index", -1).find("must be a whole number"), std::string::npos);
  EXPECT_NE(with("index", 1).find("run 1 is recorded twice"), std::string::npos);
  EXPECT_NE(with("values", Json::array({"cma", "x", "y"})).find("\"values\" has 3 entries"),
            std::string::npos);
  EXPECT_NE(with("values", Json::array({"straight"})).find("is not that of the record's world"),
            std::string::npos);
  EXPECT_NE(with("seed", 2).find("is not that of the record's world"), std::string::npos);
  EXPECT_NE(with("status", "ok\nforged").find("\"status\" must be one of"), std::string::npos);
  EXPECT_NE(with("summary", Json::array()).find("\"summary\" must be a map or null"),
            std::string::npos);
  EXPECT_NE(with("error", std::string(9000, 'x')).find("\"error\" is 9000 bytes, more than"),
            std::string::npos);
  Json j = shard(2, 2);
  j["results"][0]["index"] = 0;  // run 0 is shard 1's
  EXPECT_NE(errors_of(j).find("run 0 is not a run of shard 2/2"), std::string::npos);
  j = shard(1, 1);
  j["fingerprint"] = "fedcba9876543210";
  EXPECT_NE(errors_of(j).find("not of the sweep of its folder's sweep.json"), std::string::npos);
  j = shard(1, 1);
  j["results"].push_back(j["results"][0]);
  EXPECT_NE(errors_of(j).find("says it is complete with 3 records"), std::string::npos);
}

TEST(ShardFile, ErrorsAreCappedPerFileAndJsonErrorsLocated) {
  Json j = shard(1, 1);
  j["runs_total"] = 1000;
  j["runs_in_shard"] = 1000;
  j["complete"] = false;
  j["results"] = Json::array();
  for (int i = 0; i < 500; ++i) j["results"].push_back(Json::object());
  Manifest m = kSweep;
  m.runs = 1000;
  const std::string e = errors_of(j, &m);
  EXPECT_NE(e.find("... and "), std::string::npos);
  EXPECT_LE(std::count(e.begin(), e.end(), '\n'), kMaxErrorsPerFile + 1);

  Diagnostics d;
  EXPECT_FALSE(parse_shard("{\"format\": 1,\n  \"x\": [1, 2,,", "f.json", nullptr, d));
  EXPECT_NE(all_messages(d).find("f.json:2:14: error: not valid JSON"), std::string::npos)
      << all_messages(d);
  EXPECT_EQ(all_messages(d).find("json.exception"), std::string::npos) << all_messages(d);
  // Found by shard_merge_fuzz: a number beyond a double is nlohmann's out_of_range, not a
  // parse error.
  Diagnostics huge;
  EXPECT_FALSE(parse_shard("{\"format\":\n 770437e5099}", "f.json", nullptr, huge));
  EXPECT_NE(all_messages(huge).find("f.json:2:2: error: not valid JSON: number overflow"),
            std::string::npos)
      << all_messages(huge);
  Diagnostics deep;
  EXPECT_FALSE(parse_shard(std::string(100000, '['), "f.json", nullptr, deep));
  EXPECT_NE(all_messages(deep).find("f.json:1:65: error: lists and maps nested more than 64"),
            std::string::npos)
      << all_messages(deep);
}

TEST(ShardFile, NamesAndBounds) {
  int k = 0, n = 0;
  EXPECT_TRUE(parse_shard_file_name("shard-3-of-8.json", k, n));
  EXPECT_EQ(k, 3);
  EXPECT_EQ(n, 8);
  for (const char* bad :
       {"shard-0-of-8.json", "shard-9-of-8.json", "shard-1-of-30000000.json", "shard-01-of-8.json",
        "shard--1-of-8.json", "shard-1-of-8.json.tmp", "x.json", "shard-1-of-.json"})
    EXPECT_FALSE(parse_shard_file_name(bad, k, n)) << bad;
  EXPECT_EQ(runs_in_shard(10, 3, 4), 2);  // runs 2 and 6
  EXPECT_EQ(runs_in_shard(2, 5, 8), 0);
  EXPECT_EQ(shard_file_bound(4, 1, 2), kMaxManifestBytes + 2 * kMaxRecordBytes);
}

// Writes the folder of a sweep whose only shard file is `j`, named after its split.
fs::path sweep_folder(const std::string& name, const Json& j) {
  const fs::path d = scratch(name);
  fs::create_directories(d / "shards");
  std::ofstream(d / "sweep.json") << manifest_json(kSweep).dump();
  std::ofstream(d / "shards" /
                ("shard-" + std::to_string(j["shard"]["index"].get<int>()) + "-of-" +
                 std::to_string(j["shard"]["count"].get<int>()) + ".json"))
      << j.dump();
  return d;
}

TEST(SweepMerge, TheMissingShardsAreCountedNotAllListed) {
  Json j = shard(1, 1000000);
  const fs::path d = sweep_folder("missing", j);
  const auto t0 = std::chrono::steady_clock::now();
  const MergeOutcome m = merge_sweep({d.string()}, (d / "out").string());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  EXPECT_FALSE(m.complete);
  EXPECT_EQ(m.missing_count, 999999);
  ASSERT_EQ(m.missing.size(), 20u);
  EXPECT_EQ(m.missing.front(), "2/1000000");
  EXPECT_EQ(m.finished, 1);
}

TEST(SweepMerge, BadShardsAreRefusedBeforeAnythingIsWritten) {
  Json j = shard(1, 1);
  j["results"][0].erase("hash");
  const fs::path d = sweep_folder("refused", j);
  try {
    merge_sweep({d.string()}, (d / "out").string());
    FAIL() << "merged";
  } catch (const MergeRefused& e) {
    EXPECT_NE(all_messages(e.diag).find("missing key \"hash\""), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(d / "out/sweep.json"));
  EXPECT_FALSE(fs::exists(d / "out/sweep.partial.csv"));
}

TEST(SweepTables, EveryTextFieldIsQuotedAsCsvNeeds) {
  Json r = record(0, "a,b", 1);
  r["status"] = "ok\nforged,row";
  r["hash"] = "x\"y";
  const TableInfo info{"s.yaml", "f", 1, {"planner.type"}, {"success"}};
  const std::string csv = sweep_csv(info, {r});
  EXPECT_NE(csv.find(",\"ok\nforged,row\","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"x\"\"y\","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"a,b\","), std::string::npos) << csv;
}

TEST(ReadAt, FifosAndLinksAreRefusedWithoutBlocking) {
  const fs::path d = scratch("read_at");
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
  fs::create_symlink("/etc/passwd", d / "link");
  std::ofstream(d / "big") << std::string(100, 'x');
  const OutputDir dir = OutputDir::open_existing(d.string());
  std::string text, error;
  bool missing = true;
  EXPECT_FALSE(read_regular_at(dir.fd(), "fifo", 1000, text, error, &missing));
  EXPECT_EQ(error, "is a FIFO (named pipe), not a file");
  EXPECT_FALSE(missing);
  EXPECT_FALSE(read_regular_at(dir.fd(), "link", 1000, text, error));
  EXPECT_EQ(error, "is a symbolic link, not a file (links are never followed)");
  EXPECT_FALSE(read_regular_at(dir.fd(), "big", 99, text, error));
  EXPECT_EQ(error, "is 100 bytes, more than the 99 allowed");
  EXPECT_TRUE(read_regular_at(dir.fd(), "big", 100, text, error));
  EXPECT_FALSE(read_regular_at(dir.fd(), "none", 100, text, error, &missing));
  EXPECT_TRUE(missing);
  EXPECT_LT(open_dir_at(dir.fd(), "link", error), 0);
  EXPECT_EQ(error, "is a symbolic link, not a directory (links are never followed)");
}

TEST(ReadAt, ACopyKeepsTheHolesOfASparseFile) {
  const fs::path d = scratch("sparse");
  {
    const int fd = ::open((d / "sparse").c_str(), O_WRONLY | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::pwrite(fd, "x", 1, 1 << 29), 1);  // one byte at 512 MiB
    ASSERT_EQ(::ftruncate(fd, 1ll << 30), 0);     // 1 GiB long
    ::close(fd);
  }
  const OutputDir from = OutputDir::open_existing(d.string());
  const OutputDir to = OutputDir::open((d / "to").string());
  std::string error;
  ASSERT_TRUE(copy_regular_at(from.fd(), "sparse", 2ull << 30, to, "copy", error)) << error;
  struct stat st {};
  ASSERT_EQ(::stat((d / "to/copy").c_str(), &st), 0);
  EXPECT_EQ(st.st_size, 1ll << 30);
  EXPECT_LT(st.st_blocks * 512, 1 << 24) << "the copy takes " << st.st_blocks * 512 << " bytes";
  EXPECT_FALSE(fs::exists(d / "to/copy.tmp"));
  EXPECT_FALSE(copy_regular_at(from.fd(), "sparse", 1 << 20, to, "small", error));
  EXPECT_FALSE(fs::exists(d / "to/small"));
  EXPECT_FALSE(fs::exists(d / "to/small.tmp"));
}

}  // namespace
}  // namespace cmasim::sweep
