// Parsing and checking a sweep spec, building its plan, and putting a cell's values into a
// world's YAML tree for the world loader.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <span>
#include <sstream>
#include <utility>

#include "cmasim/spec/closest_match.hpp"
#include "cmasim/spec/world_loader.hpp"
#include "cmasim/sweep/executable_identity.hpp"
#include "sweep_impl.hpp"

namespace cmasim::sweep {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kSpecKeys[] = {"worlds", "grid", "points", "seeds", "metrics"};
constexpr long long kMaxRuns = 1000000;
constexpr long long kMaxSeeds = 100000;
const std::vector<std::string> kDefaultMetrics = {"success", "time_to_goal", "path_ratio",
                                                  "contacts"};

// summary.json figures a metric may name (N: a community or drone index).
constexpr std::string_view kSummaryMetrics[] = {"sim_time",
                                                "steps",
                                                "obstacle_energy.initial",
                                                "obstacle_energy.final",
                                                "collisions.drone_obstacle",
                                                "collisions.drone_drone",
                                                "collisions.drone_arena",
                                                "collisions.obstacle_obstacle",
                                                "collisions.obstacle_arena"};
constexpr std::string_view kCommunityFields[] = {"success",
                                                 "time_to_goal",
                                                 "mean_path_length",
                                                 "path_ratio",
                                                 "contacts.drone_obstacle",
                                                 "contacts.drone_drone",
                                                 "contacts.drone_arena",
                                                 "min_separation",
                                                 "min_clearance",
                                                 "order_parameter",
                                                 "stall_events"};
constexpr std::string_view kDroneFields[] = {"reached",        "time_to_goal",  "path_length",
                                             "min_separation", "min_clearance", "collisions",
                                             "disarmed"};

// " (did you mean 'X'?)" when a candidate is a likely typo of `word`, else "".
std::string did_you_mean(std::string_view word, std::span<const std::string_view> candidates) {
  const auto best = closest_match(word, candidates);
  return best ? " (did you mean '" + std::string(*best) + "'?)" : "";
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "'" + n.Scalar() + "'";
}

std::string flow(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

// A whole number in [0, 2^64) written in decimal.
std::optional<std::uint64_t> unsigned_scalar(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  const std::string& s = n.Scalar();
  if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  try {
    std::size_t used = 0;
    const unsigned long long v = std::stoull(s, &used);
    if (used != s.size()) return std::nullopt;
    return v;
  } catch (...) {
    return std::nullopt;
  }
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
}

bool valid_metric(const std::string& m) {
  for (const char* d : kDerivedMetrics)
    if (m == d) return true;
  for (std::string_view s : kSummaryMetrics)
    if (m == s) return true;
  for (const auto& [prefix, fields] :
       {std::pair{std::string("communities."), std::span<const std::string_view>(kCommunityFields)},
        std::pair{std::string("drones."), std::span<const std::string_view>(kDroneFields)}}) {
    if (m.rfind(prefix, 0) != 0) continue;
    const std::string rest = m.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    if (dot == std::string::npos || !is_index(rest.substr(0, dot))) return false;
    for (std::string_view f : fields)
      if (rest.substr(dot + 1) == f) return true;
  }
  return false;
}

std::vector<std::string_view> metric_names() {
  std::vector<std::string_view> v(std::begin(kDerivedMetrics), std::end(kDerivedMetrics));
  v.insert(v.end(), std::begin(kSummaryMetrics), std::end(kSummaryMetrics));
  return v;
}

class SpecReader {
 public:
  SpecReader(std::string file, Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}
  SourceLoc at(const YAML::Node& n) const {
    SourceLoc l{file_, 0, 0};
    if (n.IsDefined() && !n.Mark().is_null())
      l.line = n.Mark().line + 1, l.column = n.Mark().column + 1;
    return l;
  }
  void error(const YAML::Node& n, const std::string& m) { diag_.error(at(n), m); }
  void error(const SourceLoc& l, const std::string& m) { diag_.error(l, m); }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  Diagnostics& diag_;
};

std::optional<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// "planner.vmax" -> {"planner", "vmax"}; empty on a malformed path.
std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::string seg;
  for (char c : path) {
    if (c == '.') {
      if (seg.empty()) return {};
      out.push_back(seg);
      seg.clear();
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') {
      seg += c;
    } else {
      return {};
    }
  }
  if (seg.empty()) return {};
  out.push_back(seg);
  return out;
}

void register_tree(CellTree& t, const YAML::Node& n, const std::string& spec_file) {
  SourceLoc l{spec_file, 0, 0};
  if (!n.Mark().is_null()) l.line = n.Mark().line + 1, l.column = n.Mark().column + 1;
  t.located.emplace_back(n, l);
  if (n.IsSequence()) {
    for (const YAML::Node& c : n) register_tree(t, c, spec_file);
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      register_tree(t, kv.first, spec_file);
      register_tree(t, kv.second, spec_file);
    }
  }
}

// A tree's content with map keys sorted: equal for equal worlds whatever order keys were
// written or put in (the fingerprint hashes this).
void canonical(const YAML::Node& n, std::string& out) {
  if (n.IsMap()) {
    std::vector<std::pair<std::string, YAML::Node>> kv;
    for (const auto& p : n) {
      std::string k;
      canonical(p.first, k);
      kv.emplace_back(std::move(k), p.second);
    }
    std::sort(kv.begin(), kv.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    out += '{';
    for (const auto& [k, v] : kv) {
      out += k + ':';
      canonical(v, out);
      out += ',';
    }
    out += '}';
  } else if (n.IsSequence()) {
    out += '[';
    for (const YAML::Node& c : n) {
      canonical(c, out);
      out += ',';
    }
    out += ']';
  } else if (n.IsScalar()) {
    out += std::to_string(n.Scalar().size()) + '"' + n.Scalar();
  } else {
    out += '~';
  }
}

std::string emit(const YAML::Node& root) {
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

}  // namespace

YamlNodeLocator CellTree::locator() const {
  return [this](const YAML::Node& n) -> std::optional<SourceLoc> {
    try {
      for (const auto& [node, loc] : located)
        if (node.is(n)) return loc;
    } catch (const YAML::Exception&) {
    }
    return std::nullopt;
  };
}

bool Sweep::Impl::build_tree(int world, int cell, CellTree& out, Diagnostics* diag) const {
  const WorldFile& w = worlds[world];
  out.root = YAML::Load(w.text);
  out.located.clear();
  bool ok = true;
  const auto fail = [&](const Parameter& p, const std::string& m) {
    if (diag) diag->error(p.loc, "'" + p.path + "' does not fit " + w.written + ": " + m);
    ok = false;
  };
  for (std::size_t pi = 0; pi < parameters.size(); ++pi) {
    const std::optional<Value>& v = cells[cell].values[pi];
    if (!v) continue;
    const Parameter& p = parameters[pi];
    YAML::Node cur = out.root;
    std::string where = "the world";
    for (std::size_t i = 0; i < p.segments.size(); ++i) {
      const std::string& seg = p.segments[i];
      const bool last = i + 1 == p.segments.size();
      if (cur.IsMap()) {
        const YAML::Node child = std::as_const(cur)[seg];
        if (last) {
          if (child.IsDefined()) cur.remove(seg);
          YAML::Node key(seg);
          out.located.emplace_back(key, p.loc);
          cur.force_insert(key, v->node);
          register_tree(out, v->node, spec_path);
        } else if (child.IsDefined() && (child.IsMap() || child.IsSequence())) {
          cur.reset(child);
        } else if (!child.IsDefined()) {
          // A key the world leaves at its default: the sweep writes it (the loader then says
          // whether it exists).
          YAML::Node key(seg), map(YAML::NodeType::Map);
          out.located.emplace_back(key, p.loc);
          out.located.emplace_back(map, p.loc);
          cur.force_insert(key, map);
          cur.reset(map);
        } else {
          fail(p, "'" + seg + "' in " + where + " is " + describe(child) + ", not a map");
          break;
        }
      } else if (cur.IsSequence()) {
        if (!is_index(seg)) {
          fail(p, where + " is a list: give an index 0.." + std::to_string(cur.size() - 1) +
                      " instead of '" + seg + "'");
          break;
        }
        const std::size_t idx = std::stoul(seg);
        if (idx >= cur.size()) {
          fail(p, where + " has " + std::to_string(cur.size()) + " entries, so there is no " +
                      std::to_string(idx));
          break;
        }
        if (last) {
          cur[idx] = v->node;
          register_tree(out, v->node, spec_path);
        } else {
          YAML::Node child = cur[idx];
          cur.reset(child);
        }
      } else {
        fail(p, where + " is " + describe(cur) + ", not a map or list");
        break;
      }
      where = "'" + seg + "'";
    }
  }
  return ok;
}

std::unique_ptr<const WorldSpec> Sweep::Impl::load_run(int index, Diagnostics& diag) const {
  const PlannedRun& r = runs[index];
  CellTree t;
  if (!build_tree(r.world, r.cell, t, &diag)) return nullptr;
  LoadOptions o;
  o.seed = r.info.seed;
  return load_world_tree(t.root, worlds[r.world].path, worlds[r.world].base_dir, o, diag,
                         t.locator());
}

Sweep::Sweep() : impl_(std::make_unique<Impl>()) {}
Sweep::~Sweep() = default;

const std::string& Sweep::spec_path() const {
  return impl_->spec_path;
}
int Sweep::run_count() const {
  return static_cast<int>(impl_->runs.size());
}
const RunInfo& Sweep::run(int index) const {
  return impl_->runs[index].info;
}
const std::vector<std::string>& Sweep::parameters() const {
  return impl_->parameter_names;
}
const std::vector<std::string>& Sweep::metrics() const {
  return impl_->metrics;
}
const std::string& Sweep::fingerprint() const {
  return impl_->fingerprint;
}

std::string Sweep::run_world_yaml(int index) const {
  const PlannedRun& r = impl_->runs[index];
  CellTree t;
  impl_->build_tree(r.world, r.cell, t, nullptr);
  t.root["seed"] = r.info.seed;
  const WorldFile& w = impl_->worlds[r.world];
  return "# cmasim sweep " + impl_->spec_path + ", run " + std::to_string(index) + ": " +
         w.written + " with the cell's values and seed.\n# Relative paths in it resolve against " +
         (w.base_dir.empty() ? "." : w.base_dir) + "/.\n" + emit(t.root);
}

std::unique_ptr<Sweep> Sweep::load(const std::string& spec_path, Diagnostics& diag) {
  const int errors_before = diag.error_count();
  YAML::Node root;
  if (!parse_yaml_map_file(spec_path, "sweep spec", root, diag)) return nullptr;
  std::unique_ptr<Sweep> sweep(new Sweep());
  Impl& s = *sweep->impl_;
  s.spec_path = spec_path;
  s.spec = root;
  SpecReader r(spec_path, diag);
  std::string spec_dir = fs::path(spec_path).parent_path().string();

  // Top-level keys.
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (!seen.insert(key).second) r.error(kv.first, "the key '" + key + "' is given twice");
    if (std::find(std::begin(kSpecKeys), std::end(kSpecKeys), key) == std::end(kSpecKeys))
      r.error(kv.first, "unknown key '" + key + "' in the sweep spec" +
                            did_you_mean(key, kSpecKeys) +
                            "; the keys are worlds, grid, points, seeds, metrics");
  }

  // worlds: one file or a list of files, relative to the spec.
  const YAML::Node worlds = root["worlds"];
  if (!worlds.IsDefined()) {
    r.error(root, "missing required key 'worlds' (the world files to sweep)");
  } else {
    std::vector<YAML::Node> items;
    if (worlds.IsScalar())
      items.push_back(worlds);
    else if (worlds.IsSequence())
      for (const YAML::Node& n : worlds) items.push_back(n);
    else
      r.error(worlds,
              "expected a world file or a list of them for 'worlds', got " + describe(worlds));
    if (worlds.IsSequence() && worlds.size() == 0) r.error(worlds, "'worlds' is empty");
    std::set<std::string> paths;
    for (const YAML::Node& n : items) {
      if (!n.IsScalar() || n.Scalar().empty()) {
        r.error(n, "expected a world file name, got " + describe(n));
        continue;
      }
      WorldFile w;
      w.written = n.Scalar();
      w.loc = r.at(n);
      fs::path p = fs::path(w.written);
      if (p.is_relative() && !spec_dir.empty()) p = fs::path(spec_dir) / p;
      w.path = p.lexically_normal().string();
      w.base_dir = fs::path(w.path).parent_path().string();
      if (w.base_dir.empty()) w.base_dir = ".";
      if (!paths.insert(w.path).second) {
        r.error(n, "the world '" + w.written + "' is listed twice");
        continue;
      }
      YAML::Node tree;
      Diagnostics wd;
      if (!parse_yaml_map_file(w.path, "world file", tree, wd)) {
        for (const Diagnostic& d : wd.all()) diag.error(d.loc, d.message);
        diag.note(w.loc, "the world named here");
        continue;
      }
      w.text = read_file(w.path).value_or("");
      s.worlds.push_back(std::move(w));
    }
  }

  // Parameters: the grid's keys, then any new keys of the points.
  std::map<std::string, int> param_of;
  const auto add_param = [&](const YAML::Node& key) -> int {
    if (!key.IsScalar()) {
      r.error(key, "expected a dotted key path such as planner.vmax, got " + describe(key));
      return -1;
    }
    const std::string path = key.Scalar();
    if (auto it = param_of.find(path); it != param_of.end()) return it->second;
    Parameter p;
    p.path = path;
    p.segments = split_path(path);
    p.loc = r.at(key);
    if (p.segments.empty()) {
      r.error(key, "'" + path +
                       "' is not a key path: words of letters, digits, _ or - joined by "
                       "dots, list entries by their index (communities.0.count)");
      return -1;
    }
    if (p.segments[0] == "seed" && p.segments.size() == 1) {
      r.error(key, "the seed is swept with the top-level 'seeds:' key, not in the grid");
      return -1;
    }
    for (const Parameter& q : s.parameters) {
      const std::size_t n = std::min(q.segments.size(), p.segments.size());
      if (std::equal(q.segments.begin(), q.segments.begin() + static_cast<std::ptrdiff_t>(n),
                     p.segments.begin())) {
        r.error(key, "'" + path + "' overlaps '" + q.path + "' (" + std::to_string(q.loc.line) +
                         ":" + std::to_string(q.loc.column) + "): one would overwrite the other");
        return -1;
      }
    }
    s.parameters.push_back(p);
    s.parameter_names.push_back(path);
    param_of[path] = static_cast<int>(s.parameters.size()) - 1;
    return param_of[path];
  };
  const auto value_of = [&](const YAML::Node& n) { return Value{n, flow(n), r.at(n)}; };

  struct Axis {
    int param;
    std::vector<Value> values;
  };
  std::vector<Axis> axes;
  const YAML::Node grid = root["grid"];
  if (grid.IsDefined()) {
    if (!grid.IsMap()) {
      r.error(grid, "expected a map of key path: [values] for 'grid', got " + describe(grid));
    } else if (grid.size() == 0) {
      r.error(grid, "the grid is empty: give at least one key path with a list of values");
    } else {
      std::set<std::string> keys;
      for (const auto& kv : grid) {
        if (kv.first.IsScalar() && !keys.insert(kv.first.Scalar()).second) {
          r.error(kv.first, "'" + kv.first.Scalar() + "' is given twice in the grid");
          continue;
        }
        const int p = add_param(kv.first);
        if (!kv.second.IsSequence()) {
          r.error(kv.second, "expected a list of values for '" + flow(kv.first) + "', got " +
                                 describe(kv.second) + " (write [" + flow(kv.second) +
                                 "] for a single value)");
          continue;
        }
        if (kv.second.size() == 0) {
          r.error(kv.second, "'" + flow(kv.first) + "' has no values: the grid would be empty");
          continue;
        }
        Axis a{p, {}};
        std::set<std::string> canon;
        for (const YAML::Node& v : kv.second) {
          Value val = value_of(v);
          if (!canon.insert(val.canonical).second)
            r.error(v,
                    "the value " + val.canonical + " is given twice for '" + flow(kv.first) + "'");
          a.values.push_back(val);
        }
        if (p >= 0) axes.push_back(std::move(a));
      }
    }
  }
  std::vector<std::vector<std::pair<int, Value>>> points;
  std::vector<SourceLoc> point_locs;
  const YAML::Node pts = root["points"];
  if (pts.IsDefined()) {
    if (!pts.IsSequence() || pts.size() == 0) {
      r.error(pts,
              "expected a non-empty list of points (maps of key path: value) for 'points', "
              "got " +
                  describe(pts));
    } else {
      for (const YAML::Node& pt : pts) {
        if (!pt.IsMap() || pt.size() == 0) {
          r.error(pt, "expected a point: a map of key path: value, got " + describe(pt));
          continue;
        }
        std::vector<std::pair<int, Value>> assign;
        for (const auto& kv : pt) {
          const int p = add_param(kv.first);
          if (p >= 0) assign.emplace_back(p, value_of(kv.second));
        }
        points.push_back(std::move(assign));
        point_locs.push_back(r.at(pt));
      }
    }
  }

  // seeds: a list, or {from: a, to: b}.
  const YAML::Node seeds = root["seeds"];
  if (!seeds.IsDefined()) {
    r.error(root, "missing required key 'seeds' (a list, or {from: 1, to: 20})");
  } else if (seeds.IsSequence()) {
    std::set<std::uint64_t> uniq;
    if (seeds.size() == 0) r.error(seeds, "'seeds' is empty");
    if (static_cast<long long>(seeds.size()) > kMaxSeeds)
      r.error(seeds, "more than " + std::to_string(kMaxSeeds) + " seeds");
    else
      for (const YAML::Node& n : seeds) {
        const auto v = unsigned_scalar(n);
        if (!v)
          r.error(n, "a seed must be a whole number >= 0, got " + describe(n));
        else if (!uniq.insert(*v).second)
          r.error(n, "the seed " + n.Scalar() + " is given twice");
        else
          s.seeds.push_back(*v);
      }
  } else if (seeds.IsMap()) {
    for (const auto& kv : seeds)
      if (!kv.first.IsScalar() || (kv.first.Scalar() != "from" && kv.first.Scalar() != "to"))
        r.error(kv.first, "unknown key " + describe(kv.first) + " in 'seeds': use from and to");
    const auto from = unsigned_scalar(seeds["from"]), to = unsigned_scalar(seeds["to"]);
    if (!from || !to) {
      r.error(seeds, "'seeds' as a range needs whole numbers from and to, e.g. {from: 1, to: 20}");
    } else if (*to < *from) {
      r.error(seeds["to"], "'to' (" + std::to_string(*to) + ") is below 'from' (" +
                               std::to_string(*from) + "): no seeds");
    } else if (*to - *from >= static_cast<std::uint64_t>(kMaxSeeds)) {
      r.error(seeds, "more than " + std::to_string(kMaxSeeds) + " seeds");
    } else {
      for (std::uint64_t v = *from;; ++v) {
        s.seeds.push_back(v);
        if (v == *to) break;
      }
    }
  } else {
    r.error(seeds,
            "expected a list of seeds or {from: a, to: b} for 'seeds', got " + describe(seeds));
  }

  // metrics
  const YAML::Node metrics = root["metrics"];
  if (!metrics.IsDefined()) {
    s.metrics = kDefaultMetrics;
  } else if (!metrics.IsSequence() || metrics.size() == 0) {
    r.error(metrics,
            "expected a non-empty list of metric names for 'metrics', got " + describe(metrics));
  } else {
    for (const YAML::Node& n : metrics) {
      const std::string m = n.IsScalar() ? n.Scalar() : "";
      if (!valid_metric(m)) {
        r.error(n, "unknown metric " + describe(n) + did_you_mean(m, metric_names()) +
                       "; see docs/sweep.md for the names (a summary.json figure such as "
                       "communities.0.path_ratio, or a derived one: success, clean, contacts, "
                       "time_to_goal, path_ratio, ...)");
      } else if (std::find(s.metrics.begin(), s.metrics.end(), m) != s.metrics.end()) {
        r.error(n, "the metric '" + m + "' is listed twice");
      } else {
        s.metrics.push_back(m);
      }
    }
  }
  if (diag.error_count() > errors_before) return nullptr;

  // Cells: the grid's product (the last key varies fastest), then the points.
  long long grid_cells = axes.empty() ? (points.empty() ? 1 : 0) : 1;
  for (const Axis& a : axes)
    grid_cells = std::min(grid_cells * static_cast<long long>(a.values.size()), kMaxRuns + 1);
  const long long total = (grid_cells + static_cast<long long>(points.size())) *
                          static_cast<long long>(s.worlds.size()) *
                          static_cast<long long>(s.seeds.size());
  if (grid_cells > kMaxRuns || total > kMaxRuns) {
    r.error(root, "the sweep has more than " + std::to_string(kMaxRuns) +
                      " runs (worlds x cells x seeds); split it into several specs");
    return nullptr;
  }
  const std::size_t np = s.parameters.size();
  for (long long c = 0; c < grid_cells; ++c) {
    Cell cell;
    cell.values.resize(np);
    cell.loc = r.at(grid);
    long long rest = c;
    for (std::size_t a = axes.size(); a-- > 0;) {
      const long long n = static_cast<long long>(axes[a].values.size());
      cell.values[axes[a].param] = axes[a].values[static_cast<std::size_t>(rest % n)];
      rest /= n;
    }
    s.cells.push_back(std::move(cell));
  }
  for (std::size_t p = 0; p < points.size(); ++p) {
    Cell cell;
    cell.values.resize(np);
    cell.loc = point_locs[p];
    for (auto& [param, v] : points[p]) cell.values[param] = v;
    s.cells.push_back(std::move(cell));
  }

  // The plan, with each cell's world tree built once (paths that do not fit are errors).
  std::set<std::string> hashes;
  s.cell_world_sha.resize(s.worlds.size() * s.cells.size());
  std::set<std::string> reported;
  for (std::size_t w = 0; w < s.worlds.size(); ++w) {
    for (std::size_t c = 0; c < s.cells.size(); ++c) {
      CellTree t;
      Diagnostics local;
      if (!s.build_tree(static_cast<int>(w), static_cast<int>(c), t, &local)) {
        for (const Diagnostic& d : local.all())
          if (reported.insert(format_diagnostic(d)).second) diag.error(d.loc, d.message);
        continue;
      }
      std::string content;
      canonical(t.root, content);
      s.cell_world_sha[w * s.cells.size() + c] = sha256_hex(executable_identity() + "\n" + content);
    }
  }
  if (diag.error_count() > errors_before) return nullptr;
  std::string fp;
  for (std::size_t w = 0; w < s.worlds.size(); ++w) {
    for (std::size_t c = 0; c < s.cells.size(); ++c) {
      std::vector<std::pair<std::string, std::string>> params;
      for (std::size_t p = 0; p < np; ++p)
        if (s.cells[c].values[p])
          params.emplace_back(s.parameters[p].path, s.cells[c].values[p]->canonical);
      std::sort(params.begin(), params.end());
      for (std::uint64_t seed : s.seeds) {
        PlannedRun run;
        run.world = static_cast<int>(w);
        run.cell = static_cast<int>(c);
        run.info.index = static_cast<int>(s.runs.size());
        run.info.world = s.worlds[w].written;
        run.info.seed = seed;
        for (std::size_t p = 0; p < np; ++p)
          run.info.values.push_back(s.cells[c].values[p] ? s.cells[c].values[p]->canonical : "");
        run.info.hash = cell_hash(run.info.world, params, seed);
        if (!hashes.insert(run.info.hash).second) {
          diag.error(s.cells[c].loc,
                     "this cell repeats another cell of the sweep (same world, "
                     "values and seed " +
                         std::to_string(seed) + ")");
          return nullptr;
        }
        fp += run.info.hash + " " + s.cell_world_sha[w * s.cells.size() + c] + " " +
              std::to_string(seed) + "\n";
        s.runs.push_back(std::move(run));
      }
    }
  }
  s.fingerprint = sha256_hex(fp).substr(0, 16);
  return sweep;
}

bool Sweep::validate(int shard_index, int shard_count, Diagnostics& diag) const {
  constexpr int kMaxShown = 40;
  std::set<std::string> seen;
  int hidden = 0;
  bool ok = true;
  for (const PlannedRun& r : impl_->runs) {
    if (r.info.index % shard_count != shard_index - 1) continue;
    Diagnostics d;
    const auto spec = impl_->load_run(r.info.index, d);
    bool new_error = false;
    for (const Diagnostic& x : d.all()) {
      if (x.severity == Severity::Note) continue;
      if (!seen.insert(format_diagnostic(x)).second) continue;
      if (static_cast<int>(seen.size()) > kMaxShown) {
        ++hidden;
        continue;
      }
      if (x.severity == Severity::Error) {
        diag.error(x.loc, x.message);
        new_error = true;
      } else {
        diag.warning(x.loc, x.message);
      }
    }
    if (!spec) {
      ok = false;
      if (new_error) {
        std::string what = "in run " + std::to_string(r.info.index) + " (" + r.info.world;
        for (std::size_t p = 0; p < impl_->parameters.size(); ++p)
          if (!r.info.values[p].empty())
            what += ", " + impl_->parameters[p].path + " = " + r.info.values[p];
        what += ", seed " + std::to_string(r.info.seed) + ")";
        SourceLoc at = impl_->cells[r.cell].loc;
        for (const auto& v : impl_->cells[r.cell].values)
          if (v) {
            at = v->loc;
            break;
          }
        diag.note(at, what);
      }
    }
  }
  if (hidden > 0)
    diag.note({impl_->spec_path, 0, 0}, std::to_string(hidden) + " more problems not shown");
  return ok;
}

}  // namespace cmasim::sweep
