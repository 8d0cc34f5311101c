#pragma once
// sweep.json and shard files (shards/shard-K-of-N.json) as bytes: bounded, parsed and checked
// record by record before the merge (or a resume) uses anything in them. No filesystem here:
// tests/fuzz/shard_merge_fuzz.cpp feeds this layer arbitrary bytes.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/spec/diagnostics.hpp"
#include "records.hpp"

namespace cmasim::sweep {

// The most runs a spec plans (docs/sweep.md), and so the most shards a split can have.
inline constexpr int kMaxSweepRuns = 1'000'000;
// sweep.json: the spec's name, parameters and metrics, all from a spec file of at most 16 MiB.
inline constexpr std::uint64_t kMaxManifestBytes = 16u << 20;
// One run's record (result.json, summary.json, cell.json, and each record of a shard file): a
// summary.json takes about 1.6 KB per drone in one-drone communities, so this holds worlds of
// some 40 000 drones.
inline constexpr std::uint64_t kMaxRecordBytes = 64u << 20;
// A record's "error": why the run failed and the last 2 000 bytes of its stderr.
inline constexpr std::size_t kMaxErrorBytes = 8192;
// Lists and maps nested deeper than this are refused (a summary nests 4 deep; sweep.csv's
// columns are flattened recursively).
inline constexpr int kMaxJsonDepth = 64;
// Errors reported per file before "... and N more".
inline constexpr int kMaxErrorsPerFile = 20;

// What sweep.json says about the sweep of its folder.
struct Manifest {
  std::string spec, fingerprint;
  int runs = 0;
  std::vector<std::string> parameters, metrics;
};

// sweep.json's contents.
Json manifest_json(const Manifest& m);

// The runs of shard K/N in a sweep of `runs` runs (index % N == K - 1).
int runs_in_shard(int runs, int k, int n);
// The size a shard file of shard K/N may have: sweep.json's bound and one record per run.
std::uint64_t shard_file_bound(int runs, int k, int n);
// "shard-K-of-N.json" with 1 <= K <= N <= kMaxSweepRuns (no leading zeros, no sign).
bool parse_shard_file_name(std::string_view name, int& k, int& n);

// Parses and checks sweep.json's text; nullopt with every problem in `diag` (`file:line:col`).
std::optional<Manifest> parse_manifest(std::string_view text, const std::string& file,
                                       Diagnostics& diag);

struct ShardFile {
  Manifest sweep;  // the shard's own header (runs_total as `runs`)
  int index = 0, count = 0;
  bool complete = false;
  std::vector<Json> results;  // sorted by index; each one checked by record_problem
};

// Parses and checks a shard file's text: the header (format, shard K/N, counts), and every
// record against it (index an integer of this shard in [0, runs_total), once; the hash that of
// the record's own world, values and seed; as many values as parameters; a known status). With
// `expect` (the folder's sweep.json) the header must also be that sweep's. nullopt with every
// problem in `diag`.
std::optional<ShardFile> parse_shard(std::string_view text, const std::string& file,
                                     const Manifest* expect, Diagnostics& diag);

// Why a run record cannot be used ("" if it can): every key a record has, of its type
// (docs/sweep.md), a known status, as many values as `parameters`, and its hash that of its
// world, values and seed.
std::string record_problem(const Json& r, const std::vector<std::string>& parameters);

// Parses JSON text bounded in depth; nullopt with the error (and its place) in `diag`.
std::optional<Json> parse_bounded_json(std::string_view text, const std::string& file,
                                       Diagnostics& diag);

}  // namespace cmasim::sweep
