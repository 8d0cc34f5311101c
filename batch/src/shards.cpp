#include "cmasim/batch/shards.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace cmasim::batch {
namespace {

// A whole number in [0, 2^31); nullopt otherwise.
std::optional<long> whole(const char* s) {
  if (!s || !*s) return std::nullopt;
  long v = 0;
  const char* end = s + std::char_traits<char>::length(s);
  const auto [p, ec] = std::from_chars(s, end, v);
  if (ec != std::errc() || p != end || v < 0 || v > 0x7fffffffL) return std::nullopt;
  return v;
}

}  // namespace

bool parse_shard(const std::string& s, int& k, int& n) {
  const std::size_t slash = s.find('/');
  if (slash == std::string::npos) return false;
  const auto a = whole(s.substr(0, slash).c_str()), b = whole(s.substr(slash + 1).c_str());
  if (!a || !b) return false;
  k = static_cast<int>(*a);
  n = static_cast<int>(*b);
  return n >= 1 && k >= 1 && k <= n;
}

std::optional<ShardChoice> choose_shard(const std::string& explicit_kn, int shards,
                                        const EnvLookup& env, std::string& error) {
  ShardChoice c;
  if (!explicit_kn.empty()) {
    if (!parse_shard(explicit_kn, c.index, c.count)) {
      error = "--shard must be K/N with 1 <= K <= N, not '" + explicit_kn + "'";
      return std::nullopt;
    }
    c.source = "--shard";
    return c;
  }
  const char* id_s = env("SLURM_ARRAY_TASK_ID");
  if (!id_s) {
    if (shards > 1) {
      error = "--shards " + std::to_string(shards) +
              " names the array this task belongs to, but SLURM_ARRAY_TASK_ID is not set; "
              "outside a Slurm array task give --shard K/N";
      return std::nullopt;
    }
    return c;
  }
  const auto id = whole(id_s);
  if (!id) {
    error = std::string("SLURM_ARRAY_TASK_ID is not a whole number: '") + id_s + "'";
    return std::nullopt;
  }
  c.source = "SLURM_ARRAY_TASK_ID";
  if (shards > 0) {
    if (*id >= shards) {
      error = "SLURM_ARRAY_TASK_ID " + std::to_string(*id) + " is outside the array 0-" +
              std::to_string(shards - 1) + " of --shards " + std::to_string(shards);
      return std::nullopt;
    }
    c.index = static_cast<int>(*id) + 1;
    c.count = shards;
    return c;
  }
  const auto count = whole(env("SLURM_ARRAY_TASK_COUNT"));
  const auto lo = whole(env("SLURM_ARRAY_TASK_MIN"));
  const auto hi = whole(env("SLURM_ARRAY_TASK_MAX"));
  if (!count || !lo || !hi || *count < 1 || *hi < *lo) {
    error =
        "inside a Slurm array task, SLURM_ARRAY_TASK_COUNT, _MIN and _MAX must be set; "
        "pass --shard K/N or --shards N";
    return std::nullopt;
  }
  if (*hi - *lo + 1 != *count) {
    error = "the Slurm array is not contiguous (tasks " + std::to_string(*lo) + "-" +
            std::to_string(*hi) + ", " + std::to_string(*count) +
            " of them: a resubmitted subset?); pass --shards N to say how many shards there are";
    return std::nullopt;
  }
  c.index = static_cast<int>(*id - *lo) + 1;
  c.count = static_cast<int>(*count);
  return c;
}

std::optional<ShardChoice> choose_shard(const std::string& explicit_kn, int shards,
                                        std::string& error) {
  return choose_shard(
      explicit_kn, shards, [](const char* k) { return std::getenv(k); }, error);
}

std::string format_array_list(std::vector<int> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::string s;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!s.empty()) s += ",";
    s += std::to_string(ids[i]);
    if (j > i) s += (j == i + 1 ? "," : "-") + std::to_string(ids[j]);
    i = j + 1;
  }
  return s;
}

std::optional<std::vector<int>> parse_array_list(const std::string& s, int limit) {
  std::vector<int> ids;
  std::stringstream in(s);
  std::string part;
  if (s.empty()) return std::nullopt;
  while (std::getline(in, part, ',')) {
    const std::size_t dash = part.find('-');
    const auto a = whole(part.substr(0, dash).c_str());
    const auto b = dash == std::string::npos ? a : whole(part.substr(dash + 1).c_str());
    if (!a || !b || *b < *a || *b >= limit) return std::nullopt;
    for (long v = *a; v <= *b; ++v) ids.push_back(static_cast<int>(v));
  }
  if (s.back() == ',') return std::nullopt;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

bool fail_shard_on_purpose(const ShardChoice& shard) {
  const auto k = whole(std::getenv("CMASIM_TEST_FAIL_SHARD"));
  if (!k || shard.count <= 1 || *k != shard.index) return false;
  std::fprintf(stderr, "cmasim: failing shard %d/%d on purpose (CMASIM_TEST_FAIL_SHARD=%ld)\n",
               shard.index, shard.count, *k);
  return true;
}

}  // namespace cmasim::batch
