// Running a sweep's runs, J at a time, each in a child process of its own; resume, shard
// files and merge.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "cmasim/batch/child_pool.hpp"
#include "cmasim/export/mcap_exporter.hpp"
#include "cmasim/export/scene_file.hpp"
#include "cmasim/export/tum_exporter.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/recording/run.hpp"
#include "cmasim/render/paths_plot.hpp"
#include "cmasim/render/png_io.hpp"
#include "records.hpp"
#include "sweep_impl.hpp"

namespace cmasim::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kStderrTail = 2000;  // bytes of a failed run's stderr kept in sweep.csv

// Exit codes of a run's child process.
constexpr int kChildCompleted = 0, kChildLoadError = 2, kChildException = 3, kChildDiverged = 4,
              kChildInterrupted = 5;

std::optional<Json> read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return Json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string input_of(const Sweep::Impl& s, int index) {
  const PlannedRun& r = s.runs[index];
  return sha256_hex(s.cell_world_sha(r.world, r.cell) + " seed " + std::to_string(r.seed))
      .substr(0, 16);
}

// The last kStderrTail bytes of a file, from a line start.
std::string tail_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from =
      std::max<std::streamoff>(0, size - static_cast<std::streamoff>(kStderrTail));
  in.seekg(from);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (from > 0) {
    const std::size_t nl = s.find('\n');
    if (nl != std::string::npos) s = s.substr(nl + 1);
  }
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

Json base_record(const Sweep& sw, int index) {
  const RunInfo& info = sw.run(index);
  Json r;
  r["index"] = index;
  r["hash"] = info.hash;
  r["input"] = input_of(sw.impl(), index);
  r["world"] = info.world;
  r["values"] = info.values;
  r["seed"] = info.seed;
  r["status"] = "pending";
  r["error"] = "";
  r["derived"] = nullptr;
  r["summary"] = nullptr;
  r["run_wall_time"] = nullptr;
  return r;
}

[[noreturn]] void child_main(const Sweep& sw, int index, const OutputDir& dir,
                             const std::string& cell_json) {
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  ::signal(SIGHUP, SIG_DFL);
  int out = -1, err = -1;
  try {
    out = dir.create("stdout.log");
    err = dir.create("stderr.log");
  } catch (const std::exception&) {
    ::_exit(kChildException);
  }
  ::dup2(out, STDOUT_FILENO);
  ::dup2(err, STDERR_FILENO);
  ::close(out);
  ::close(err);
  // The cell's description and its world, written here rather than by the parent before the
  // fork: each is an fsync'd file, and the parent starts the runs one after another, so with
  // the files written there every run started a few milliseconds late.
  try {
    dir.write_atomically("cell.json", cell_json);
    dir.write_atomically("world.yaml", sw.run_world_yaml(index));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cmasim: error: %s\n", e.what());
    std::fflush(stderr);
    ::_exit(kChildException);
  }
  // Test hook (tests/sweep, docs/sweep.md): this run crashes as a segfaulting simulation would.
  if (const char* c = std::getenv("CMASIM_TEST_CRASH_RUN"); c && std::to_string(index) == c) {
    std::fprintf(stderr, "cmasim: run %d crashes on purpose (CMASIM_TEST_CRASH_RUN)\n", index);
    std::fflush(stderr);
    std::abort();
  }
  int code = kChildException;
  try {
    Diagnostics d;
    const auto spec = sw.impl().load_run(index, d);
    d.print(std::cerr);
    if (!spec) ::_exit(kChildLoadError);
    // The outputs `cmasim run` writes for this world (its record: keys included).
    RunOptions o;
    o.out = dir;
    o.writer_thread = false;  // this run is one job of the pool, which fills the other cores
    render::PathRecorder paths;
    o.observers.push_back(&paths);
    exports::write_scene_file(o.out, *spec);
    std::unique_ptr<exports::McapExporter> mcap;
    std::unique_ptr<exports::TumExporter> tum;
    if (spec->record.mcap) {
      exports::McapExportOptions mo;
      const McapCompressionKind kind = spec->record.mcap_compression;
      mo.threaded = false;  // one job of the pool, as the CSV rows (o.writer_thread)
      mo.compression = kind == McapCompressionKind::None  ? exports::McapCompression::None
                       : kind == McapCompressionKind::Lz4 ? exports::McapCompression::Lz4
                                                          : exports::McapCompression::Zstd;
      mcap = std::make_unique<exports::McapExporter>(*spec, o.out, mo);
      o.sinks.push_back(mcap.get());
    }
    if (spec->record.tum) {
      tum = std::make_unique<exports::TumExporter>(*spec, o.out);
      o.sinks.push_back(tum.get());
    }
    // paths.png before summary.json, whose "complete": true then covers it too.
    o.finishers.emplace_back([&]() -> std::string {
      try {
        const render::RgbaImage plot = render::draw_paths_plot(*spec, paths);
        render::write_png(dir, "paths.png", plot.width, plot.height, plot.rgba.data(),
                          render::kPlotPng);
      } catch (const std::exception& e) {
        return e.what();
      }
      return {};
    });
    const RunResult r = run_world(*spec, o);
    if (r.outcome == RunOutcome::Diverged || r.outcome == RunOutcome::RecordingFailed)
      std::fprintf(stderr, "cmasim: error: %s\n", r.failure.c_str());
    code = r.outcome == RunOutcome::Completed         ? kChildCompleted
           : r.outcome == RunOutcome::Diverged        ? kChildDiverged
           : r.outcome == RunOutcome::RecordingFailed ? kChildException
                                                      : kChildInterrupted;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cmasim: error: %s\n", e.what());
  }
  std::fflush(nullptr);
  ::_exit(code);
}

std::string signal_name(int sig) {
  const char* s = ::strsignal(sig);
  return s ? s : "signal " + std::to_string(sig);
}

Json finish_record(const Sweep& sw, const batch::ForkedChild& c, int status, bool timed_out,
                   const fs::path& dir) {
  Json r = base_record(sw, c.index);
  r["run_wall_time"] = std::chrono::duration<double>(Clock::now() - c.start).count();
  std::optional<Json> summary = read_json(dir / "summary.json");
  std::string why;
  if (timed_out) {
    r["status"] = "timeout";
    why = "killed after the --run-timeout";
  } else if (WIFSIGNALED(status)) {
    r["status"] = "crashed";
    why = "the run's process died of " + signal_name(WTERMSIG(status));
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == kChildCompleted && summary) {
    r["status"] = "ok";
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == kChildDiverged) {
    r["status"] = "diverged";
  } else {
    r["status"] = "failed";
    why = "the run's process exited with status " + std::to_string(WEXITSTATUS(status));
  }
  if (summary && record_status(r) != "crashed" && record_status(r) != "timeout") {
    r["summary"] = *summary;
    r["derived"] = derived_metrics(*summary);
  }
  if (record_status(r) != "ok") {
    const std::string tail = tail_of(dir / "stderr.log");
    r["error"] = why.empty() ? tail : tail.empty() ? why : why + "; stderr: " + tail;
  }
  return r;
}

void write_manifest(const OutputDir& out, const Sweep& sw) {
  Json m;
  m["format"] = kManifestFormat;
  m["spec"] = sw.spec_path();
  m["fingerprint"] = sw.fingerprint();
  m["runs"] = sw.run_count();
  m["parameters"] = sw.parameters();
  m["metrics"] = sw.metrics();
  out.write_atomically("sweep.json", m.dump(2) + "\n");
}

std::string shard_name(int k, int n) {
  return "shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".json";
}

void write_shard(const OutputDir& out, const Sweep& sw, int k, int n, bool complete,
                 const std::vector<Json>& records) {
  Json j;
  j["format"] = kShardFormat;
  j["spec"] = sw.spec_path();
  j["fingerprint"] = sw.fingerprint();
  j["shard"] = {{"index", k}, {"count", n}};
  j["runs_total"] = sw.run_count();
  int mine = 0;
  for (int i = 0; i < sw.run_count(); ++i) mine += i % n == k - 1;
  j["runs_in_shard"] = mine;
  j["complete"] = complete;
  j["parameters"] = sw.parameters();
  j["metrics"] = sw.metrics();
  j["results"] = records;
  out.subdir("shards").write_atomically(shard_name(k, n), j.dump() + "\n");
}

TableInfo table_info(const Sweep& sw) {
  return {sw.spec_path(), sw.fingerprint(), sw.run_count(), sw.parameters(), sw.metrics()};
}

void print_progress(int done, int total, int failed, double elapsed) {
  const double eta = done > 0 ? elapsed / done * (total - done) : 0.0;
  std::fprintf(stderr, "\r%d/%d runs, %d failed, %.0f s elapsed, ETA %.0f s  ", done, total, failed,
               elapsed, eta);
}

}  // namespace

bool shard_complete(const std::string& out_dir, const std::string& fingerprint, int k, int n) {
  const auto j = read_json(fs::path(out_dir) / "shards" / shard_name(k, n));
  return j && j->value("format", "") == kShardFormat &&
         j->value("fingerprint", "") == fingerprint && j->value("complete", false);
}

void remove_stale_shards(const std::string& out_dir, const std::string& fingerprint) {
  const OutputDir out = OutputDir::open(out_dir);
  if (!out.exists("shards")) return;
  const OutputDir shards = out.subdir("shards");  // never through a link
  for (const std::string& name : shards.list()) {
    const auto j = read_json(fs::path(shards.display(name)));
    if (!j || j->value("fingerprint", "") != fingerprint) shards.remove_tree(name);
  }
}

void claim_output(const Sweep& sw, const std::string& out_dir, bool force, bool whole) {
  // Every file goes through the folder's fd: no link inside --out is followed (docs/security.md).
  const OutputDir out = OutputDir::open(out_dir);
  out.subdir("runs");
  // One output directory holds one sweep: a different one is mixed in only when asked.
  if (const auto m = read_json(fs::path(out_dir) / "sweep.json")) {
    if (m->value("fingerprint", "") == sw.fingerprint()) return;
    if (!force)
      throw SpecChanged(
          "'" + out_dir + "' holds runs of another sweep (spec " +
          m->value("spec", std::string("?")) + ", fingerprint " +
          m->value("fingerprint", std::string("?")) + "; this one is " + sw.fingerprint() +
          "): the spec, a world file, the seeds or the cmasim build changed. Pass --force to keep "
          "the runs whose world and seed are unchanged and run the rest, or "
          "choose another --out");
    if (whole) remove_stale_shards(out_dir, sw.fingerprint());
  }
  write_manifest(out, sw);
}

SweepOutcome run_sweep(const Sweep& sw, const SweepOptions& o) {
  const int k = o.shard_index, n = o.shard_count;
  claim_output(sw, o.out_dir, o.force, n == 1);
  const OutputDir out_dir = OutputDir::open(o.out_dir);
  const OutputDir runs = out_dir.subdir("runs");
  const fs::path out(o.out_dir);

  std::vector<int> todo;
  std::map<int, Json> done;
  SweepOutcome outcome;
  for (int i = 0; i < sw.run_count(); ++i) {
    if (i % n != k - 1) continue;
    ++outcome.runs;
    const RunInfo& info = sw.run(i);
    if (auto rec = read_json(out / "runs" / info.hash / "result.json")) {
      const bool same =
          rec->value("input", "") == input_of(sw.impl(), i) && rec->value("hash", "") == info.hash;
      const bool ok = rec->value("status", "") == "ok";
      if (same && (ok || !o.retry_failed)) {
        // The record's position and columns follow this spec (a --force mix may renumber).
        Json r = base_record(sw, i);
        for (const char* key : {"status", "error", "derived", "summary", "run_wall_time"})
          r[key] = (*rec)[key];
        done.emplace(i, std::move(r));
        ++outcome.reused;
        continue;
      }
    }
    todo.push_back(i);
  }

  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const bool show = o.progress && ::isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  auto last_write = Clock::now();
  int failed = 0;
  for (const auto& [i, r] : done) failed += record_status(r) != "ok";
  const auto records = [&] {
    std::vector<Json> v;
    for (const auto& [i, r] : done) v.push_back(r);
    return v;
  };
  const auto checkpoint = [&](bool force_write) {
    if (!force_write && Clock::now() - last_write < std::chrono::seconds(1)) return;
    write_shard(out_dir, sw, k, n, false, records());
    last_write = Clock::now();
  };
  checkpoint(true);

  batch::ChildPoolOptions pool;
  pool.jobs = jobs;
  pool.timeout_s = o.run_timeout_s;
  pool.stop = o.stop;
  pool.after_poll = [&] {
    if (show)
      print_progress(static_cast<int>(done.size()), outcome.runs, failed,
                     std::chrono::duration<double>(Clock::now() - t0).count());
  };
  // A run's process writes its files into runs/<hash>/ and nothing into the pool's pipe, which
  // it holds open until it exits.
  const auto start = [&](int i) {
    runs.remove_tree(sw.run(i).hash);  // what a killed earlier attempt left (no link followed)
    const OutputDir dir = runs.subdir(sw.run(i).hash);
    Json cell = base_record(sw, i);
    for (const char* key : {"status", "error", "derived", "summary", "run_wall_time"})
      cell.erase(key);
    cell["spec"] = sw.spec_path();
    const std::string cell_json = cell.dump(2) + "\n";
    return batch::fork_child(i,
                             [&sw, i, dir, &cell_json](int) { child_main(sw, i, dir, cell_json); });
  };
  const auto finished = [&](const batch::ForkedChild& c, int status, bool timed_out) {
    const OutputDir dir = runs.subdir(sw.run(c.index).hash);
    Json r = finish_record(sw, c, status, timed_out, fs::path(dir.path()));
    dir.write_atomically("result.json", r.dump(2) + "\n");
    failed += record_status(r) != "ok";
    done[c.index] = std::move(r);
    checkpoint(false);
  };
  const bool interrupted = !batch::run_child_pool(todo, pool, start, finished);
  if (show) std::fprintf(stderr, "\n");

  outcome.finished = static_cast<int>(done.size());
  outcome.failed = failed;
  outcome.complete = !interrupted && outcome.finished == outcome.runs;
  const std::vector<Json> recs = records();
  write_shard(out_dir, sw, k, n, outcome.complete, recs);
  if (n == 1) write_tables(o.out_dir, table_info(sw), recs, outcome.complete);
  return outcome;
}

MergeOutcome merge_sweep(const std::vector<std::string>& dirs, const std::string& out_dir) {
  struct Found {
    Json shard;
    fs::path dir;
  };
  std::vector<Found> shards;
  for (const std::string& d : dirs) {
    const fs::path sd = fs::path(d) / "shards";
    std::error_code ec;
    if (!fs::is_directory(sd, ec))
      throw std::invalid_argument("'" + d + "' holds no shard files (no " + sd.string() + "/)");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(sd))
      if (e.path().extension() == ".json" && e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      auto j = read_json(f);
      if (!j || j->value("format", "") != kShardFormat)
        throw std::invalid_argument(f.string() + ": not a cmasim sweep shard file");
      shards.push_back({std::move(*j), fs::path(d)});
    }
  }
  if (shards.empty()) throw std::invalid_argument("no shard files found to merge");
  const Json& first = shards.front().shard;
  const std::string fp = first.value("fingerprint", "");
  const int n = first["shard"].value("count", 0);
  std::map<int, const Found*> by_k;
  for (const Found& f : shards) {
    if (f.shard.value("fingerprint", "") != fp)
      throw std::invalid_argument("the shard files belong to different sweeps (fingerprints " + fp +
                                  " and " + f.shard.value("fingerprint", std::string()) + ")");
    const int fk = f.shard["shard"].value("index", 0), fn = f.shard["shard"].value("count", 0);
    if (fn != n)
      throw std::invalid_argument("the shard files split the sweep differently (" +
                                  std::to_string(n) + " and " + std::to_string(fn) + " shards)");
    if (!by_k.emplace(fk, &f).second)
      throw std::invalid_argument("shard " + std::to_string(fk) + "/" + std::to_string(n) +
                                  " is given twice (in " + by_k[fk]->dir.string() + " and " +
                                  f.dir.string() + ")");
  }
  MergeOutcome m;
  std::map<int, Json> records;
  const OutputDir out = OutputDir::open(out_dir);
  const OutputDir out_runs = out.subdir("runs");  // never through a link
  for (int k = 1; k <= n; ++k) {
    auto it = by_k.find(k);
    if (it == by_k.end() || !it->second->shard.value("complete", false))
      m.missing.push_back(std::to_string(k) + "/" + std::to_string(n));
    if (it == by_k.end()) continue;
    for (const Json& r : it->second->shard["results"]) {
      const int i = r["index"].get<int>();
      if (i % n != k - 1)
        throw std::invalid_argument("shard " + std::to_string(k) + "/" + std::to_string(n) +
                                    " holds run " + std::to_string(i) + ", which is not its own");
      records[i] = r;
      // The run's own directory comes along when the shards wrote elsewhere.
      const std::string hash = r["hash"].get<std::string>();
      if (!is_safe_path_component(hash))
        throw std::invalid_argument("shard " + std::to_string(k) + "/" + std::to_string(n) +
                                    " names a run folder that is not one safe name: '" + hash +
                                    "'");
      const fs::path from = it->second->dir / "runs" / hash;
      const fs::path to = fs::path(out_runs.display(hash));
      std::error_code ec;
      if (fs::exists(from, ec) && !out_runs.exists(hash) &&
          fs::weakly_canonical(from, ec) != fs::weakly_canonical(to, ec)) {
        // Into out/runs/, opened above without following a link; links inside the copied
        // run are copied as links, never followed.
        fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
      }
    }
  }
  TableInfo info;
  info.spec = first.value("spec", "");
  info.fingerprint = fp;
  info.runs_total = first.value("runs_total", 0);
  info.parameters = first["parameters"].get<std::vector<std::string>>();
  info.metrics = first["metrics"].get<std::vector<std::string>>();
  std::vector<Json> recs;
  for (auto& [i, r] : records) {
    recs.push_back(r);
    m.failed += record_status(r) != "ok";
  }
  m.runs = info.runs_total;
  m.finished = static_cast<int>(recs.size());
  m.complete = m.missing.empty() && m.finished == m.runs;
  // The merged directory is a sweep directory like any other (resume works on it).
  Json manifest;
  manifest["format"] = kManifestFormat;
  manifest["spec"] = info.spec;
  manifest["fingerprint"] = fp;
  manifest["runs"] = info.runs_total;
  manifest["parameters"] = info.parameters;
  manifest["metrics"] = info.metrics;
  if (!read_json(fs::path(out_dir) / "sweep.json"))
    out.write_atomically("sweep.json", manifest.dump(2) + "\n");
  write_tables(out_dir, info, recs, m.complete);
  return m;
}

}  // namespace cmasim::sweep
