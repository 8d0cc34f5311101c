// sweep.json and shard files: bounded, parsed and checked before anything in them is used.
// Every problem is reported at its place in the file (`file:line:col`), found again in the text
// by a small scanner once nlohmann has accepted it, and only for the few errors reported.
#include "shard_file.hpp"

#include <algorithm>
#include <charconv>
#include <set>

#include "cell_id.hpp"

namespace cmasim::sweep {
namespace {

constexpr const char* kStatuses[] = {"ok", "failed", "diverged", "crashed", "timeout"};

// --- Places in valid JSON text -----------------------------------------------------------------

SourceLoc loc_at(std::string_view text, const std::string& file, std::size_t offset) {
  offset = std::min(offset, text.size());
  SourceLoc l{file, 1, 1};
  const std::size_t nl = text.rfind('\n', offset == 0 ? std::string_view::npos : offset - 1);
  l.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
  l.column =
      1 + static_cast<int>(nl == std::string_view::npos || offset == 0 ? offset : offset - nl - 1);
  return l;
}

std::size_t skip_ws(std::string_view t, std::size_t i) {
  while (i < t.size() && (t[i] == ' ' || t[i] == '\t' || t[i] == '\n' || t[i] == '\r')) ++i;
  return i;
}

// One past the string that starts at t[i] == '"'.
std::size_t string_end(std::string_view t, std::size_t i) {
  for (++i; i < t.size(); ++i) {
    if (t[i] == '\\')
      ++i;
    else if (t[i] == '"')
      return i + 1;
  }
  return t.size();
}

// One past the value that starts at t[i].
std::size_t value_end(std::string_view t, std::size_t i) {
  if (i >= t.size()) return t.size();
  if (t[i] == '"') return string_end(t, i);
  if (t[i] == '{' || t[i] == '[') {
    int depth = 0;
    for (; i < t.size(); ++i) {
      if (t[i] == '"') {
        i = string_end(t, i) - 1;
      } else if (t[i] == '{' || t[i] == '[') {
        ++depth;
      } else if (t[i] == '}' || t[i] == ']') {
        if (--depth == 0) return i + 1;
      }
    }
    return t.size();
  }
  while (i < t.size() && std::string_view(",}] \t\r\n").find(t[i]) == std::string_view::npos) ++i;
  return i;
}

// Where the member `key` of the object at t[obj] is written (its key), or obj without one.
std::size_t member_at(std::string_view t, std::size_t obj, std::string_view key) {
  if (obj >= t.size() || t[obj] != '{') return obj;
  std::size_t i = skip_ws(t, obj + 1);
  while (i < t.size() && t[i] == '"') {
    const std::size_t k_end = string_end(t, i);
    const bool hit = t.substr(i + 1, k_end - i - 2) == key;
    if (hit) return i;
    std::size_t v = skip_ws(t, k_end);
    if (v < t.size() && t[v] == ':') v = skip_ws(t, v + 1);
    i = skip_ws(t, value_end(t, v));
    if (i < t.size() && t[i] == ',') i = skip_ws(t, i + 1);
  }
  return obj;
}

// The value of `key` in the object at t[obj] (npos without it).
std::size_t member_value_at(std::string_view t, std::size_t obj, std::string_view key) {
  const std::size_t k = member_at(t, obj, key);
  if (k == obj) return std::string_view::npos;
  std::size_t v = skip_ws(t, string_end(t, k));
  return v < t.size() && t[v] == ':' ? skip_ws(t, v + 1) : std::string_view::npos;
}

// Where element `n` of the list at t[arr] is written (or arr).
std::size_t element_at(std::string_view t, std::size_t arr, std::size_t n) {
  if (arr >= t.size() || t[arr] != '[') return arr;
  std::size_t i = skip_ws(t, arr + 1);
  for (std::size_t k = 0; k < n && i < t.size() && t[i] != ']'; ++k) {
    i = skip_ws(t, value_end(t, i));
    if (i < t.size() && t[i] == ',') i = skip_ws(t, i + 1);
  }
  return i;
}

// Reports a file's problems at their places, at most kMaxErrorsPerFile of them.
class Report {
 public:
  Report(std::string_view text, const std::string& file, Diagnostics& diag)
      : text_(text), file_(file), diag_(diag), top_(skip_ws(text, 0)) {}
  ~Report() {
    if (errors_ > kMaxErrorsPerFile)
      diag_.note(SourceLoc{file_, 0, 0}, "... and " + std::to_string(errors_ - kMaxErrorsPerFile) +
                                             " more problems in this file");
  }
  void at(std::size_t offset, const std::string& message) {
    if (++errors_ <= kMaxErrorsPerFile) diag_.error(loc_at(text_, file_, offset), message);
  }
  // At the top-level key (or the file's start).
  void key(std::string_view k, const std::string& message) {
    at(member_at(text_, top_, k), message);
  }
  // At key `k` of record `n` of the top-level "results" list (or that record).
  void record(std::size_t n, std::string_view k, const std::string& message) {
    if (errors_ >= kMaxErrorsPerFile) {  // counted, not located (each place is a scan)
      ++errors_;
      return;
    }
    const std::size_t list = member_value_at(text_, top_, "results");
    const std::size_t rec = list == std::string_view::npos ? top_ : element_at(text_, list, n);
    at(k.empty() ? rec : member_at(text_, rec, k), message);
  }
  int errors() const { return errors_; }

 private:
  std::string_view text_;
  const std::string& file_;
  Diagnostics& diag_;
  std::size_t top_;
  int errors_ = 0;
};

// --- Checked access ------------------------------------------------------------------------------

// A whole number in [lo, hi] at `key` of `j`, else an error message in `why`.
std::optional<std::uint64_t> whole_at(const Json& j, const char* key, std::uint64_t lo,
                                      std::uint64_t hi, std::string& why) {
  const auto it = j.find(key);
  if (it == j.end()) {
    why = std::string("missing key \"") + key + "\"";
    return std::nullopt;
  }
  if (!it->is_number_unsigned() || it->get<std::uint64_t>() < lo || it->get<std::uint64_t>() > hi) {
    why = std::string("\"") + key + "\" must be a whole number in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "], got " + it->dump().substr(0, 40);
    return std::nullopt;
  }
  return it->get<std::uint64_t>();
}

// Why `j[key]` is not of the kind `is` tests ("" if it is).
template <typename Is>
std::string kind_problem(const Json& j, const char* key, const char* what, Is is) {
  const auto it = j.find(key);
  if (it == j.end()) return std::string("missing key \"") + key + "\"";
  if (!is(*it)) return std::string("\"") + key + "\" must be " + what + ", got " + it->type_name();
  return "";
}

bool is_string_list(const Json& j) {
  return j.is_array() &&
         std::all_of(j.begin(), j.end(), [](const Json& v) { return v.is_string(); });
}

bool is_hex16(const std::string& s) {
  return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

// The first key of `keys` that `problem` finds wrong, with the problem.
std::pair<const char*, std::string> header_problem(const Json& j) {
  const auto str = [](const Json& v) { return v.is_string(); };
  for (const char* k : {"spec", "fingerprint"})
    if (std::string p = kind_problem(j, k, "a string", str); !p.empty()) return {k, p};
  if (!is_hex16(j["fingerprint"].get<std::string>()))
    return {"fingerprint", "\"fingerprint\" must be 16 hex digits"};
  for (const char* k : {"parameters", "metrics"})
    if (std::string p = kind_problem(j, k, "a list of strings", is_string_list); !p.empty())
      return {k, p};
  return {"", ""};
}

// The header fields header_problem found right, with `runs` runs.
Manifest header_of(const Json& j, std::uint64_t runs) {
  return {j["spec"].get<std::string>(), j["fingerprint"].get<std::string>(), static_cast<int>(runs),
          j["parameters"].get<std::vector<std::string>>(),
          j["metrics"].get<std::vector<std::string>>()};
}

// Checks the key `key` of `r`; adds the problem to `out` (key, message) if any.
void check_key(const Json& r, const char* key, const char* what, bool (*is)(const Json&),
               std::vector<std::pair<std::string, std::string>>& out) {
  if (std::string p = kind_problem(r, key, what, is); !p.empty()) out.emplace_back(key, p);
}

// Every problem of a record, as (key, message); the key locates it ("" for the record).
std::vector<std::pair<std::string, std::string>> record_problems(
    const Json& r, const std::vector<std::string>& parameters) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!r.is_object()) return {{"", std::string("a record must be a map, got ") + r.type_name()}};
  const auto str = [](const Json& v) { return v.is_string(); };
  std::string why;
  if (!whole_at(r, "index", 0, kMaxSweepRuns - 1, why)) out.emplace_back("index", why);
  if (!whole_at(r, "seed", 0, UINT64_MAX, why)) out.emplace_back("seed", why);
  check_key(r, "hash", "a string", +str, out);
  check_key(r, "input", "a string", +str, out);
  check_key(r, "world", "a string", +str, out);
  check_key(r, "error", "a string", +str, out);
  check_key(r, "status", "a string", +str, out);
  check_key(r, "values", "a list of strings", is_string_list, out);
  check_key(
      r, "derived", "a map or null", [](const Json& v) { return v.is_object() || v.is_null(); },
      out);
  check_key(
      r, "summary", "a map or null", [](const Json& v) { return v.is_object() || v.is_null(); },
      out);
  check_key(
      r, "run_wall_time", "a number or null",
      [](const Json& v) { return v.is_number() || v.is_null(); }, out);
  // Checked as far as their kinds allow, so that one pass names every problem.
  if (const auto it = r.find("error");
      it != r.end() && it->is_string() && it->get_ref<const std::string&>().size() > kMaxErrorBytes)
    out.emplace_back("error", "\"error\" is " +
                                  std::to_string(it->get_ref<const std::string&>().size()) +
                                  " bytes, more than the " + std::to_string(kMaxErrorBytes) +
                                  " a run's error takes");
  if (const auto it = r.find("status"); it != r.end() && it->is_string() &&
                                        std::find(std::begin(kStatuses), std::end(kStatuses),
                                                  it->get<std::string>()) == std::end(kStatuses))
    out.emplace_back("status", "\"status\" must be one of ok, failed, diverged, crashed, timeout");
  if (const auto it = r.find("values");
      it != r.end() && it->is_array() && it->size() != parameters.size())
    out.emplace_back("values", "\"values\" has " + std::to_string(it->size()) +
                                   " entries for the sweep's " + std::to_string(parameters.size()) +
                                   " parameters");
  if (!out.empty()) return out;
  const Json& values = r["values"];
  std::vector<std::pair<std::string, std::string>> params;
  for (std::size_t p = 0; p < parameters.size(); ++p)
    if (const std::string v = values[p].get<std::string>(); !v.empty())
      params.emplace_back(parameters[p], v);
  std::sort(params.begin(), params.end());
  const std::string hash = r["hash"].get<std::string>();
  const std::string want =
      cell_hash(r["world"].get<std::string>(), params, r["seed"].get<std::uint64_t>());
  if (hash != want)
    out.emplace_back("hash", "\"hash\" " + Json(hash).dump().substr(0, 40) +
                                 " is not that of the record's world, values and seed (" + want +
                                 ")");
  return out;
}

// The deepest nesting of lists and maps in `t` stays within kMaxJsonDepth; else the offset of
// the first bracket too deep.
std::optional<std::size_t> too_deep(std::string_view t) {
  int depth = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '"') {
      i = string_end(t, i) - 1;
    } else if (t[i] == '{' || t[i] == '[') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (t[i] == '}' || t[i] == ']') {
      --depth;
    }
  }
  return std::nullopt;
}

}  // namespace

Json manifest_json(const Manifest& m) {
  Json j;
  j["format"] = kManifestFormat;
  j["spec"] = m.spec;
  j["fingerprint"] = m.fingerprint;
  j["runs"] = m.runs;
  j["parameters"] = m.parameters;
  j["metrics"] = m.metrics;
  return j;
}

int runs_in_shard(int runs, int k, int n) {
  return runs >= k ? (runs - k) / n + 1 : 0;
}

std::uint64_t shard_file_bound(int runs, int k, int n) {
  return kMaxManifestBytes +
         static_cast<std::uint64_t>(runs_in_shard(runs, k, n)) * kMaxRecordBytes;
}

bool parse_shard_file_name(std::string_view name, int& k, int& n) {
  constexpr std::string_view kPrefix = "shard-", kMid = "-of-", kSuffix = ".json";
  if (!name.starts_with(kPrefix) || !name.ends_with(kSuffix)) return false;
  name = name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
  const std::size_t mid = name.find(kMid);
  if (mid == std::string_view::npos) return false;
  const auto number = [](std::string_view s, int& v) {
    if (s.empty() || s.size() > 7 || s[0] == '0') return false;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
  };
  return number(name.substr(0, mid), k) && number(name.substr(mid + kMid.size()), n) && k >= 1 &&
         k <= n && n <= kMaxSweepRuns;
}

std::optional<Json> parse_bounded_json(std::string_view text, const std::string& file,
                                       Diagnostics& diag) {
  if (const auto deep = too_deep(text)) {
    diag.error(loc_at(text, file, *deep),
               "lists and maps nested more than " + std::to_string(kMaxJsonDepth) + " deep");
    return std::nullopt;
  }
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // nlohmann's own text after its "[json.exception...] parse error at line L, column C: ".
    std::string what = e.what();
    if (const std::size_t colon = what.find(": "); colon != std::string::npos)
      what = what.substr(colon + 2);
    diag.error(loc_at(text, file, e.byte > 0 ? e.byte - 1 : 0), "not valid JSON: " + what);
  } catch (const Json::exception& e) {
    // A number beyond a double (1e5099: out_of_range.406, "number overflow parsing 'X'"),
    // located at its first occurrence.
    std::string what = e.what();
    if (const std::size_t close = what.find("] "); close != std::string::npos)
      what = what.substr(close + 2);
    std::size_t at = 0;
    if (const std::size_t q = what.find('\''); q != std::string::npos) {
      const std::string token = what.substr(q + 1, what.rfind('\'') - q - 1);
      at = token.empty() ? 0 : std::min(text.find(token), text.size());
    }
    diag.error(loc_at(text, file, at), "not valid JSON: " + what);
  }
  return std::nullopt;
}

std::optional<Manifest> parse_manifest(std::string_view text, const std::string& file,
                                       Diagnostics& diag) {
  auto j = parse_bounded_json(text, file, diag);
  if (!j) return std::nullopt;
  Report report(text, file, diag);
  if (!j->is_object()) {
    report.at(0, "not a sweep folder's sweep.json (not a map)");
    return std::nullopt;
  }
  if (j->value("format", Json()) != Json(kManifestFormat)) {
    report.key("format", std::string("not a sweep folder's sweep.json (\"format\" is not \"") +
                             kManifestFormat + "\")");
    return std::nullopt;
  }
  std::string why;
  const auto runs = whole_at(*j, "runs", 0, kMaxSweepRuns, why);
  if (!runs) report.key("runs", why);
  if (const auto [k, p] = header_problem(*j); !p.empty()) report.key(k, p);
  if (report.errors() > 0) return std::nullopt;
  return header_of(*j, *runs);
}

std::string record_problem(const Json& r, const std::vector<std::string>& parameters) {
  const auto problems = record_problems(r, parameters);
  return problems.empty() ? "" : problems.front().second;
}

std::optional<ShardFile> parse_shard(std::string_view text, const std::string& file,
                                     const Manifest* expect, Diagnostics& diag) {
  auto j = parse_bounded_json(text, file, diag);
  if (!j) return std::nullopt;
  Report report(text, file, diag);
  if (!j->is_object() || j->value("format", Json()) != Json(kShardFormat)) {
    report.key("format", std::string("not a cmasim sweep shard file (\"format\" is not \"") +
                             kShardFormat + "\")");
    return std::nullopt;
  }
  ShardFile s;
  std::string why;
  // The split first: every other count is bounded by the sweep's size.
  const auto runs = whole_at(*j, "runs_total", 0, kMaxSweepRuns, why);
  if (!runs) report.key("runs_total", why);
  std::optional<std::uint64_t> k, n;
  if (const std::string p =
          kind_problem(*j, "shard", "a map", [](const Json& v) { return v.is_object(); });
      !p.empty()) {
    report.key("shard", p);
  } else {
    const Json& sh = (*j)["shard"];
    if (!(n = whole_at(sh, "count", 1, kMaxSweepRuns, why))) report.key("shard", "shard " + why);
    if (n && !(k = whole_at(sh, "index", 1, *n, why))) report.key("shard", "shard " + why);
  }
  if (const auto [key, p] = header_problem(*j); !p.empty()) report.key(key, p);
  if (const std::string p = kind_problem(*j, "complete", "true or false",
                                         [](const Json& v) { return v.is_boolean(); });
      !p.empty())
    report.key("complete", p);
  if (const std::string p =
          kind_problem(*j, "results", "a list", [](const Json& v) { return v.is_array(); });
      !p.empty())
    report.key("results", p);
  if (report.errors() > 0) return std::nullopt;

  s.sweep = header_of(*j, *runs);
  s.index = static_cast<int>(*k);
  s.count = static_cast<int>(*n);
  s.complete = (*j)["complete"].get<bool>();
  const int mine = runs_in_shard(s.sweep.runs, s.index, s.count);
  if (const auto it = j->find("runs_in_shard"); it != j->end() && (*it) != Json(mine))
    report.key("runs_in_shard", "\"runs_in_shard\" must be " + std::to_string(mine) +
                                    " (the runs of shard " + std::to_string(s.index) + "/" +
                                    std::to_string(s.count) + " of " +
                                    std::to_string(s.sweep.runs) + ")");
  if (expect) {
    const auto differs = [&](const char* key, const std::string& what) {
      report.key(key, "this shard is not of the sweep of its folder's sweep.json (" + what + ")");
    };
    if (s.sweep.fingerprint != expect->fingerprint)
      differs("fingerprint", "fingerprint " + s.sweep.fingerprint + ", not " + expect->fingerprint);
    if (s.sweep.runs != expect->runs)
      differs("runs_total",
              std::to_string(s.sweep.runs) + " runs, not " + std::to_string(expect->runs));
    if (s.sweep.parameters != expect->parameters) differs("parameters", "other parameters");
    if (s.sweep.metrics != expect->metrics) differs("metrics", "other metrics");
  }
  Json& results = (*j)["results"];
  if (results.size() > static_cast<std::size_t>(mine) ||
      (s.complete && results.size() != static_cast<std::size_t>(mine)))
    report.key("results", "shard " + std::to_string(s.index) + "/" + std::to_string(s.count) +
                              " has " + std::to_string(mine) + " runs, and " +
                              (s.complete ? "says it is complete with " : "holds ") +
                              std::to_string(results.size()) + " records");
  if (report.errors() > 0) return std::nullopt;

  // Each record within a run's bound, as written (one pass over the list's text).
  if (std::size_t at = member_value_at(text, skip_ws(text, 0), "results");
      at != std::string_view::npos) {
    at = skip_ws(text, at + 1);
    for (std::size_t n_rec = 0; n_rec < results.size() && at < text.size(); ++n_rec) {
      const std::size_t end = value_end(text, at);
      if (end - at > kMaxRecordBytes)
        report.record(n_rec, "",
                      "record " + std::to_string(n_rec) + " is " + std::to_string(end - at) +
                          " bytes, more than the " + std::to_string(kMaxRecordBytes) +
                          " a run's record may take");
      at = skip_ws(text, end);
      if (at < text.size() && text[at] == ',') at = skip_ws(text, at + 1);
    }
  }
  if (report.errors() > 0) return std::nullopt;

  std::set<std::uint64_t> indices;
  std::set<std::string> hashes;
  for (std::size_t n_rec = 0; n_rec < results.size(); ++n_rec) {
    const Json& r = results[n_rec];
    const auto problems = record_problems(r, s.sweep.parameters);
    for (const auto& [key, message] : problems)
      report.record(n_rec, key, "record " + std::to_string(n_rec) + ": " + message);
    if (!problems.empty()) continue;
    const std::uint64_t i = r["index"].get<std::uint64_t>();
    if (i >= static_cast<std::uint64_t>(s.sweep.runs) ||
        static_cast<int>(i % static_cast<std::uint64_t>(s.count)) != s.index - 1)
      report.record(n_rec, "index",
                    "record " + std::to_string(n_rec) + ": run " + std::to_string(i) +
                        " is not a run of shard " + std::to_string(s.index) + "/" +
                        std::to_string(s.count) + " of " + std::to_string(s.sweep.runs) + " runs");
    else if (!indices.insert(i).second)
      report.record(
          n_rec, "index",
          "record " + std::to_string(n_rec) + ": run " + std::to_string(i) + " is recorded twice");
    if (!hashes.insert(r["hash"].get<std::string>()).second)
      report.record(n_rec, "hash",
                    "record " + std::to_string(n_rec) + ": the cell " +
                        r["hash"].get<std::string>() + " is recorded twice");
  }
  if (report.errors() > 0) return std::nullopt;
  s.results.reserve(results.size());
  for (Json& r : results) s.results.push_back(std::move(r));
  std::sort(s.results.begin(), s.results.end(), [](const Json& a, const Json& b) {
    return a["index"].get<std::uint64_t>() < b["index"].get<std::uint64_t>();
  });
  return s;
}

}  // namespace cmasim::sweep
