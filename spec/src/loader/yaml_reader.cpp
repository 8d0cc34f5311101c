#include "loader/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

namespace cmasim::loader {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string format_vec3(const Vec3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

std::string describe_bound(const Bound& b) {
  const std::string unit = b.unit.empty() ? "" : " " + std::string(b.unit);
  const bool has_lo = std::isfinite(b.lo), has_hi = std::isfinite(b.hi);
  if (has_lo && has_hi) {
    return std::string("must be in ") + (b.lo_exclusive ? "(" : "[") + format_number(b.lo) + ", " +
           format_number(b.hi) + (b.hi_exclusive ? ")" : "]") + unit;
  }
  if (has_lo)
    return std::string("must be ") + (b.lo_exclusive ? "> " : ">= ") + format_number(b.lo) + unit;
  if (has_hi)
    return std::string("must be ") + (b.hi_exclusive ? "< " : "<= ") + format_number(b.hi) + unit;
  return "must be a number";
}

int edit_distance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diag = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::optional<std::string_view> closest_match(std::string_view word,
                                              std::span<const std::string_view> candidates) {
  // A typo changes a few characters: accept up to a third of the word (at least 2). A
  // truncated spelling ("orientation" for "orientation_deg") counts as distance 1. Ties go to
  // the smaller true distance, then to the earlier candidate.
  const int limit = std::max<int>(2, static_cast<int>(word.size()) / 3);
  std::optional<std::string_view> best;
  std::pair<int, int> best_score{limit + 1, 0};
  for (std::string_view c : candidates) {
    const int d = edit_distance(word, c);
    const int score = word.size() >= 4 && c.starts_with(word) ? std::min(d, 1) : d;
    if (std::make_pair(score, d) < best_score) best_score = {score, d}, best = c;
  }
  return best;
}

std::string join(std::span<const std::string_view> words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i) out += ", ";
    out += words[i];
  }
  return out;
}

std::string describe_node(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null (an empty value)";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar: {
      std::string s = node.Scalar();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "'" + s + "'";
    }
    default:
      return "nothing";
  }
}

int RepeatIndex::find_or_add(const YAML::Node& node, int index) {
  if (!node.IsDefined() || node.Mark().is_null()) return -1;
  // Elements of one list start at different bytes, unless they are the same node.
  auto& same_pos = by_pos_[static_cast<std::size_t>(node.Mark().pos)];
  for (const auto& [earlier, earlier_index] : same_pos)
    if (earlier.is(node)) return earlier_index;
  same_pos.emplace_back(node, index);
  return -1;
}

SourceLoc Reader::loc(const YAML::Mark& mark) const {
  SourceLoc l;
  l.file = file_;
  if (!mark.is_null()) {
    l.line = mark.line + 1;
    l.column = mark.column + 1;
  }
  return l;
}

SourceLoc Reader::loc(const YAML::Node& node) const {
  if (!node.IsDefined()) return loc(YAML::Mark::null_mark());
  if (locate_ && *locate_)
    if (std::optional<SourceLoc> l = (*locate_)(node)) return *l;
  return loc(node.Mark());
}

bool Reader::expect_map(const YAML::Node& node, std::string_view what) {
  if (node.IsMap()) return true;
  error(node, "expected a map for " + std::string(what) + ", got " + describe_node(node));
  return false;
}

void Reader::check_keys(const YAML::Node& map, std::span<const std::string_view> allowed,
                        std::string_view what) {
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node k = it->first;  // a copy: `it->` yields a temporary proxy
    if (!k.IsScalar()) {
      error(k, "expected a key name in " + std::string(what) + ", got " + describe_node(k));
      continue;
    }
    const std::string& key = k.Scalar();
    if (!seen.insert(key).second) {
      error(k, "duplicate key '" + key + "' in " + std::string(what));
      continue;
    }
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string msg = "unknown key '" + key + "' in " + std::string(what);
    if (auto m = closest_match(key, allowed)) {
      msg += "; did you mean '" + std::string(*m) + "'?";
    } else {
      msg += " (valid keys: " + join(allowed) + ")";
    }
    error(k, msg);
  }
}

YAML::Node Reader::key_node(const YAML::Node& map, std::string_view key) const {
  if (map.IsMap()) {
    for (auto it = map.begin(); it != map.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->first;
  }
  return map;
}

bool Reader::require(const YAML::Node& map, std::string_view key, std::string_view what) {
  if (map[std::string(key)].IsDefined()) return true;
  error(map, "missing required key '" + std::string(key) + "' in " + std::string(what));
  return false;
}

std::optional<double> Reader::parse_scalar_number(const YAML::Node& node, std::string_view what,
                                                  bool allow_inf) {
  if (!node.IsScalar() || node.Tag() == "!") {
    const std::string got =
        node.IsScalar() ? "the quoted string " + describe_node(node) : describe_node(node);
    error(node, "expected a number for '" + std::string(what) + "', got " + got);
    return std::nullopt;
  }
  std::string_view s = node.Scalar();
  // YAML 1.2 spells the IEEE specials .inf/.nan; they are never meaningful inputs here.
  static constexpr std::string_view kInf[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"};
  static constexpr std::string_view kNegInf[] = {"-.inf", "-.Inf", "-.INF"};
  static constexpr std::string_view kNan[] = {".nan", ".NaN", ".NAN"};
  for (auto w : kInf)
    if (s == w) {
      if (allow_inf) return std::numeric_limits<double>::infinity();
      error(node, "'" + std::string(what) + "' must be finite, got " + std::string(s));
      return std::nullopt;
    }
  for (auto w : kNegInf)
    if (s == w) {
      error(node, "'" + std::string(what) + "' must be finite, got " + std::string(s));
      return std::nullopt;
    }
  for (auto w : kNan)
    if (s == w) {
      error(node, "'" + std::string(what) + "' must be a number, got NaN (" + std::string(s) + ")");
      return std::nullopt;
    }
  std::string_view body = s;
  if (!body.empty() && body.front() == '+') body.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (body.empty() || ec == std::errc::invalid_argument || end != body.data() + body.size()) {
    error(node, "expected a number for '" + std::string(what) + "', got " + describe_node(node));
    return std::nullopt;
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(v)) {
    error(node, "'" + std::string(what) + "' is out of the range of a double: " + std::string(s));
    return std::nullopt;
  }
  return v;
}

std::optional<double> Reader::number(const YAML::Node& node, std::string_view what, const Bound& b,
                                     bool allow_inf) {
  auto v = parse_scalar_number(node, what, allow_inf);
  if (!v) return v;
  const bool low = *v < b.lo || (b.lo_exclusive && *v == b.lo);
  const bool high = *v > b.hi || (b.hi_exclusive && *v == b.hi);
  if (low || high) {
    error(node, "'" + std::string(what) + "' " + describe_bound(b) + ", got " + format_number(*v));
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> Reader::integer(const YAML::Node& node, std::string_view what,
                                            std::int64_t lo, std::int64_t hi) {
  auto v = parse_scalar_number(node, what, false);
  if (!v) return std::nullopt;
  if (*v != std::floor(*v)) {
    error(node, "expected an integer for '" + std::string(what) + "', got " + node.Scalar());
    return std::nullopt;
  }
  if (*v < static_cast<double>(lo) || *v > static_cast<double>(hi)) {
    error(node, "'" + std::string(what) + "' must be in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "], got " + node.Scalar());
    return std::nullopt;
  }
  return static_cast<std::int64_t>(*v);
}

std::optional<std::uint64_t> Reader::unsigned64(const YAML::Node& node, std::string_view what) {
  if (node.IsScalar() && node.Tag() != "!") {
    std::string_view s = node.Scalar();
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (!s.empty() && ec == std::errc() && end == s.data() + s.size()) return v;
    if (ec == std::errc::result_out_of_range) {
      error(node, "'" + std::string(what) + "' must be in [0, 2^64 - 1], got " + std::string(s));
      return std::nullopt;
    }
  }
  error(node, "expected a non-negative integer for '" + std::string(what) + "', got " +
                  describe_node(node));
  return std::nullopt;
}

std::optional<bool> Reader::boolean(const YAML::Node& node, std::string_view what) {
  if (node.IsScalar() && node.Tag() != "!") {
    static constexpr std::string_view kTrue[] = {"true", "True", "TRUE", "yes", "Yes", "on", "On"};
    static constexpr std::string_view kFalse[] = {"false", "False", "FALSE", "no",
                                                  "No",    "off",   "Off"};
    const std::string& s = node.Scalar();
    for (auto w : kTrue)
      if (s == w) return true;
    for (auto w : kFalse)
      if (s == w) return false;
  }
  error(node, "expected true or false for '" + std::string(what) + "', got " + describe_node(node));
  return std::nullopt;
}

std::optional<std::string> Reader::string(const YAML::Node& node, std::string_view what) {
  if (node.IsScalar()) return node.Scalar();
  error(node, "expected a string for '" + std::string(what) + "', got " + describe_node(node));
  return std::nullopt;
}

std::optional<Vec3> Reader::vec3(const YAML::Node& node, std::string_view what, const Bound& b) {
  if (!node.IsSequence()) {
    error(node, "expected a sequence of 3 numbers [x, y, z] for '" + std::string(what) + "', got " +
                    describe_node(node));
    return std::nullopt;
  }
  if (node.size() != 3) {
    error(node, "expected 3 numbers [x, y, z] for '" + std::string(what) + "', got " +
                    std::to_string(node.size()));
    return std::nullopt;
  }
  Vec3 out;
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    auto v = number(node[i], what, b);
    if (v)
      out[i] = *v;
    else
      ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<std::array<double, 2>> Reader::range(const YAML::Node& node, std::string_view what,
                                                   const Bound& b) {
  if (node.IsScalar()) {
    auto v = number(node, what, b);
    if (!v) return std::nullopt;
    return std::array<double, 2>{*v, *v};
  }
  if (!node.IsSequence() || node.size() != 2) {
    error(node,
          "expected a number or a range [lo, hi] for '" + std::string(what) + "', got " +
              (node.IsSequence() ? std::to_string(node.size()) + " numbers" : describe_node(node)));
    return std::nullopt;
  }
  auto lo = number(node[0], what, b);
  auto hi = number(node[1], what, b);
  if (!lo || !hi) return std::nullopt;
  if (*lo > *hi) {
    error(node, "range '" + std::string(what) + "' has lo > hi: [" + format_number(*lo) + ", " +
                    format_number(*hi) + "]");
    return std::nullopt;
  }
  return std::array<double, 2>{*lo, *hi};
}

void Reader::opt_number(const YAML::Node& map, std::string_view key, double& out, const Bound& b) {
  const YAML::Node n = map[std::string(key)];
  if (!n.IsDefined()) return;
  if (auto v = number(n, key, b)) out = *v;
}

void Reader::opt_vec3(const YAML::Node& map, std::string_view key, Vec3& out, const Bound& b) {
  const YAML::Node n = map[std::string(key)];
  if (!n.IsDefined()) return;
  if (auto v = vec3(n, key, b)) out = *v;
}

void Reader::opt_bool(const YAML::Node& map, std::string_view key, bool& out) {
  const YAML::Node n = map[std::string(key)];
  if (!n.IsDefined()) return;
  if (auto v = boolean(n, key)) out = *v;
}

void Reader::opt_int(const YAML::Node& map, std::string_view key, int& out, std::int64_t lo,
                     std::int64_t hi) {
  const YAML::Node n = map[std::string(key)];
  if (!n.IsDefined()) return;
  if (auto v = integer(n, key, lo, hi)) out = static_cast<int>(*v);
}

}  // namespace cmasim::loader
