// `cmasim sweep --merge DIR... --out DIR`: every shard file of the given sweep folders, each
// bounded by its sweep's size and checked record by record (shard_file.cpp) before anything is
// written; then the runs' folders (run_copy.cpp) and the tables.
#include <fcntl.h>

#include <algorithm>
#include <map>
#include <set>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/outdir/read_at.hpp"
#include "cmasim/sweep/sweep.hpp"
#include "json_files.hpp"
#include "records.hpp"
#include "run_copy.hpp"
#include "shard_file.hpp"

namespace cmasim::sweep {
namespace {

// Shards named in the "missing or unfinished" list; the rest are counted.
constexpr std::size_t kMaxMissingListed = 20;

struct Found {
  ShardFile shard;
  std::string dir;
  std::shared_ptr<ScopedFd> dir_fd;  // the sweep folder the shard file is in
};

std::string kn(int k, int n) {
  return std::to_string(k) + "/" + std::to_string(n);
}

// The shard files of the sweep folder `d`, checked against its sweep.json; problems in `diag`.
void read_folder(const std::string& d, std::vector<Found>& found, Diagnostics& diag) {
  const SourceLoc here{d, 0, 0};
  // The folder itself is the user's choice (it may be a link); nothing inside it is followed.
  auto fd = std::make_shared<ScopedFd>(
      ::open(d.empty() ? "." : d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd->get() < 0) {
    diag.error(here, "cannot open the sweep folder: " + entry_kind_at(AT_FDCWD, d) +
                         (entry_kind_at(AT_FDCWD, d).empty() ? "not found" : ", not a folder"));
    return;
  }
  const std::string slash = d.ends_with('/') ? d : d + "/";
  bool missing = false;
  const auto text = read_text_at(fd->get(), "sweep.json", kMaxManifestBytes, slash + "sweep.json",
                                 &diag, &missing);
  if (missing) diag.note(here, "a sweep folder holds the sweep.json of its sweep");
  if (!text) return;
  const auto manifest = parse_manifest(*text, slash + "sweep.json", diag);
  if (!manifest) return;
  std::string error;
  ScopedFd shards(open_dir_at(fd->get(), "shards", error, &missing));
  if (shards.get() < 0) {
    diag.error(SourceLoc{slash + "shards", 0, 0},
               missing ? "not found: '" + d + "' holds no shard files" : error);
    return;
  }
  std::vector<std::string> names = names_at(shards.get(), kMaxSweepRuns);
  if (names.size() > static_cast<std::size_t>(kMaxSweepRuns)) {
    diag.error(SourceLoc{slash + "shards", 0, 0},
               "holds more than " + std::to_string(kMaxSweepRuns) + " entries");
    return;
  }
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    if (!name.ends_with(".json")) continue;  // shard-K-of-N.json.tmp of a write in progress
    const std::string shown = slash + "shards/" + name;
    int k = 0, n = 0;
    if (!parse_shard_file_name(name, k, n)) {
      diag.error(SourceLoc{shown, 0, 0},
                 "not a shard file's name (shard-K-of-N.json, 1 <= K <= N <= " +
                     std::to_string(kMaxSweepRuns) + ")");
      continue;
    }
    // Bounded before a byte is read: the shard's own runs, each record at most kMaxRecordBytes.
    const auto shard_text =
        read_text_at(shards.get(), name, shard_file_bound(manifest->runs, k, n), shown, &diag);
    if (!shard_text) continue;
    auto shard = parse_shard(*shard_text, shown, &*manifest, diag);
    if (!shard) continue;
    if (shard->index != k || shard->count != n) {
      diag.error(SourceLoc{shown, 0, 0}, "holds shard " + kn(shard->index, shard->count) +
                                             ", not the " + kn(k, n) + " its name says");
      continue;
    }
    found.push_back({std::move(*shard), d, fd});
  }
}

// The shards must be of one sweep and one split, each once.
std::map<int, const Found*> by_index(const std::vector<Found>& shards, Diagnostics& diag) {
  std::map<int, const Found*> by_k;
  const Found& first = shards.front();
  for (const Found& f : shards) {
    const SourceLoc at{f.dir, 0, 0};
    if (f.shard.sweep.fingerprint != first.shard.sweep.fingerprint) {
      diag.error(at, "the shard files belong to different sweeps (fingerprints " +
                         first.shard.sweep.fingerprint + " in " + first.dir + " and " +
                         f.shard.sweep.fingerprint + ")");
    } else if (f.shard.count != first.shard.count) {
      diag.error(at, "the shard files split the sweep differently (" +
                         std::to_string(first.shard.count) + " shards in " + first.dir + " and " +
                         std::to_string(f.shard.count) + ")");
    } else if (const auto [it, fresh] = by_k.emplace(f.shard.index, &f); !fresh) {
      diag.error(at, "shard " + kn(f.shard.index, f.shard.count) + " is given twice (in " +
                         it->second->dir + " and " + f.dir + ")");
    }
  }
  return by_k;
}

[[noreturn]] void refuse(Diagnostics& diag) {
  throw MergeRefused(std::move(diag));
}

}  // namespace

MergeRefused::MergeRefused(Diagnostics d)
    : std::invalid_argument([&] {
        for (const Diagnostic& x : d.all())
          if (x.severity == Severity::Error) return format_diagnostic(x);
        return std::string("the shard files cannot be merged");
      }()),
      diag(std::move(d)) {}

MergeOutcome merge_sweep(const std::vector<std::string>& dirs, const std::string& out_dir,
                         Diagnostics* warnings) {
  Diagnostics diag;
  std::vector<Found> shards;
  for (const std::string& d : dirs) read_folder(d, shards, diag);
  if (!diag.has_errors() && shards.empty())
    diag.error(SourceLoc{dirs.empty() ? std::string() : dirs.front(), 0, 0},
               "no shard files found to merge");
  if (diag.has_errors()) refuse(diag);
  const std::map<int, const Found*> by_k = by_index(shards, diag);
  if (diag.has_errors()) refuse(diag);
  const Manifest& sweep = shards.front().shard.sweep;
  const int n = shards.front().shard.count;

  MergeOutcome m;
  for (int k = 1; k <= n; ++k) {
    const auto it = by_k.find(k);
    if (it != by_k.end() && it->second->shard.complete) continue;
    if (m.missing.size() < kMaxMissingListed) m.missing.push_back(kn(k, n));
    ++m.missing_count;
  }

  // The merged folder is this sweep's, or new.
  const OutputDir out = OutputDir::open(out_dir);
  bool no_manifest = false;
  const std::string out_manifest = out.display("sweep.json");
  if (const auto text = read_text_at(out.fd(), "sweep.json", kMaxManifestBytes, out_manifest, &diag,
                                     &no_manifest)) {
    const auto there = parse_manifest(*text, out_manifest, diag);
    if (there && there->fingerprint != sweep.fingerprint)
      diag.error(SourceLoc{out_manifest, 0, 0},
                 "'" + out_dir + "' holds another sweep (fingerprint " + there->fingerprint +
                     "; the shards' is " + sweep.fingerprint + "): choose another --out");
    if (diag.has_errors()) refuse(diag);
  } else if (!no_manifest) {
    refuse(diag);
  }
  diag = Diagnostics();  // "not found" for an absent sweep.json: it is written below

  // The runs' folders come along when the shards wrote elsewhere; each whole or not at all.
  const OutputDir out_runs = out.subdir("runs");  // never through a link
  std::map<int, Json> records;
  for (const auto& [k, f] : by_k) {
    std::string error;
    bool missing = false;
    ScopedFd runs(open_dir_at(f->dir_fd->get(), "runs", error, &missing));
    if (runs.get() < 0 && !missing) diag.error(SourceLoc{f->dir + "/runs", 0, 0}, error);
    for (const Json& r : f->shard.results) {
      if (runs.get() >= 0)
        copy_run_folder(runs.get(), f->dir + "/runs", r["hash"].get<std::string>(), out_runs, diag);
      records.emplace(static_cast<int>(r["index"].get<std::uint64_t>()), r);
    }
  }
  if (warnings)
    for (const Diagnostic& d : diag.all())
      if (d.severity == Severity::Warning) warnings->warning(d.loc, d.message);
  if (diag.has_errors()) refuse(diag);

  TableInfo info{sweep.spec, sweep.fingerprint, sweep.runs, sweep.parameters, sweep.metrics};
  std::vector<Json> recs;
  recs.reserve(records.size());
  for (auto& [i, r] : records) {
    m.failed += record_status(r) != "ok";
    recs.push_back(std::move(r));
  }
  m.runs = info.runs_total;
  m.finished = static_cast<int>(recs.size());
  m.complete = m.missing_count == 0 && m.finished == m.runs;
  // The merged directory is a sweep directory like any other (resume works on it).
  if (no_manifest) {
    out.write_atomically("sweep.json", manifest_json(sweep).dump(2) + "\n");
  }
  write_tables(out_dir, info, recs, m.complete);
  return m;
}

}  // namespace cmasim::sweep
