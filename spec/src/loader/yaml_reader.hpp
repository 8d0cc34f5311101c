#pragma once
// Typed, located reads from a yaml-cpp node tree. Every failed read reports an error at the
// node's file:line:col and returns nullopt, so callers keep going and report everything.
#include "loader/yaml.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cmasim/spec/diagnostics.hpp"
#include "cmasim/spec/world_spec.hpp"
#include "cmasim/spec/world_tree.hpp"

namespace cmasim::loader {

// Inclusive/exclusive bounds of a number, with the unit used in messages.
struct Bound {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_exclusive = false;
  bool hi_exclusive = false;
  std::string_view unit = "";
};
inline constexpr Bound kAny{};
inline Bound positive(std::string_view unit = "") {
  return {0.0, Bound{}.hi, true, false, unit};
}
inline Bound non_negative(std::string_view unit = "") {
  return {0.0, Bound{}.hi, false, false, unit};
}
inline Bound in_range(double lo, double hi, std::string_view unit = "") {
  return {lo, hi, false, false, unit};
}

// "must be > 0 kg", "must be in [0, 1]".
std::string describe_bound(const Bound& b);
std::string format_number(double v);
std::string format_vec3(const Vec3& v);

// Levenshtein distance, and the closest candidate if it is close enough to be a likely typo.
int edit_distance(std::string_view a, std::string_view b);
std::optional<std::string_view> closest_match(std::string_view word,
                                              std::span<const std::string_view> candidates);
// "a, b, c"
std::string join(std::span<const std::string_view> words);

// What a node is, for "expected X, got Y" messages: "a sequence", "a map", "null", "'abc'".
std::string describe_node(const YAML::Node& node);

// Recognises list elements that are YAML aliases of an earlier element of the same list
// (`- *a`), which yaml-cpp hands out as the very same node. Reading each such node once keeps the
// loader's cost proportional to the file's size rather than to what its aliases expand to.
class RepeatIndex {
 public:
  // The index given with an earlier element that is this same node, or -1 (then this one is
  // remembered under `index`).
  int find_or_add(const YAML::Node& node, int index);

 private:
  std::unordered_map<std::size_t, std::vector<std::pair<YAML::Node, int>>> by_pos_;
};

// Where a node came from, for trees a tool assembled from several files (see world_tree.hpp).
using NodeLocator = YamlNodeLocator;

class Reader {
 public:
  Reader(std::string file, Diagnostics& diag, const NodeLocator* locate = nullptr)
      : file_(std::move(file)), diag_(&diag), locate_(locate) {}

  const std::string& file() const { return file_; }
  Diagnostics& diag() { return *diag_; }
  SourceLoc loc(const YAML::Node& node) const;
  SourceLoc loc(const YAML::Mark& mark) const;
  void error(const YAML::Node& at, std::string message) {
    diag_->error(loc(at), std::move(message));
  }
  void error(const SourceLoc& at, std::string message) { diag_->error(at, std::move(message)); }

  // True if `node` is a map; otherwise reports "expected a map for `what`".
  bool expect_map(const YAML::Node& node, std::string_view what);
  // Reports keys of `map` not in `allowed` (with a did-you-mean) and keys given twice.
  void check_keys(const YAML::Node& map, std::span<const std::string_view> allowed,
                  std::string_view what);
  // The node of the key itself (for locating "unknown key" and key-level messages).
  YAML::Node key_node(const YAML::Node& map, std::string_view key) const;
  // Reports "missing required key" at the map when `key` is absent; returns presence.
  bool require(const YAML::Node& map, std::string_view key, std::string_view what);

  // Scalar reads. `what` names the value in messages (usually the key).
  std::optional<double> number(const YAML::Node& node, std::string_view what,
                               const Bound& bound = kAny, bool allow_inf = false);
  // An integral number in [lo, hi] (read as a double first, so 1e9 is bounded, not wrapped).
  std::optional<std::int64_t> integer(const YAML::Node& node, std::string_view what,
                                      std::int64_t lo, std::int64_t hi);
  std::optional<std::uint64_t> unsigned64(const YAML::Node& node, std::string_view what);
  std::optional<bool> boolean(const YAML::Node& node, std::string_view what);
  std::optional<std::string> string(const YAML::Node& node, std::string_view what);
  std::optional<Vec3> vec3(const YAML::Node& node, std::string_view what,
                           const Bound& bound = kAny);
  // [lo, hi] with lo <= hi; a single number means [v, v].
  std::optional<std::array<double, 2>> range(const YAML::Node& node, std::string_view what,
                                             const Bound& bound = kAny);

  // Optional keys: if `map[key]` is present, read it into `out` (left unchanged on error or
  // absence).
  void opt_number(const YAML::Node& map, std::string_view key, double& out,
                  const Bound& bound = kAny);
  void opt_vec3(const YAML::Node& map, std::string_view key, Vec3& out, const Bound& bound = kAny);
  void opt_bool(const YAML::Node& map, std::string_view key, bool& out);
  void opt_int(const YAML::Node& map, std::string_view key, int& out, std::int64_t lo,
               std::int64_t hi);

 private:
  std::optional<double> parse_scalar_number(const YAML::Node& node, std::string_view what,
                                            bool allow_inf);
  std::string file_;
  Diagnostics* diag_;
  const NodeLocator* locate_ = nullptr;
};

}  // namespace cmasim::loader
