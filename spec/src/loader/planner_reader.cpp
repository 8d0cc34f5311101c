#include "loader/planner_reader.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "loader/sensor_reader.hpp"

namespace cmasim::loader {
namespace {

using planner::ParamDesc;
using planner::ParamKind;

const ParamDesc* find_param(std::string_view key) {
  for (const ParamDesc& p : planner::planner_params())
    if (p.key == key) return &p;
  return nullptr;
}

bool is_group(std::string_view prefix) {
  for (const ParamDesc& p : planner::planner_params())
    if (p.key.size() > prefix.size() && p.key.starts_with(prefix) && p.key[prefix.size()] == '.')
      return true;
  return false;
}

struct Leaf {
  std::string key;  // dotted
  YAML::Node key_node;
  YAML::Node value;
};

// Flattens nested maps into dotted keys (`weights: {goal: 2}` -> "weights.goal").
void flatten(Reader& r, const YAML::Node& map, const std::string& prefix, std::vector<Leaf>& out,
             std::set<std::string>& seen) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    // Copies: `it->` yields a temporary proxy.
    const YAML::Node key_node = it->first;
    const YAML::Node value = it->second;
    if (!key_node.IsScalar()) {
      r.error(key_node, "expected a key name in the planner block, got " + describe_node(key_node));
      continue;
    }
    const std::string key = prefix + key_node.Scalar();
    if (!seen.insert(key).second) {
      r.error(key_node, "duplicate planner key '" + key + "'");
      continue;
    }
    if (value.IsMap() && is_group(key)) {
      flatten(r, value, key + ".", out, seen);
    } else {
      out.push_back({key, key_node, value});
    }
  }
}

Bound param_bound(const ParamDesc& p) {
  return {p.min, p.max, p.min_exclusive, false, p.unit == "-" ? std::string_view() : p.unit};
}

// Reads one value into `config`; false if it was in error.
bool apply(Reader& r, const ParamDesc& p, const YAML::Node& v, planner::PlannerConfig& config) {
  const std::string what = "planner." + std::string(p.key);
  switch (p.kind) {
    case ParamKind::Number: {
      auto x = r.number(v, what, param_bound(p), std::isinf(p.max));
      if (!x) return false;
      p.set(config, *x);
      return true;
    }
    case ParamKind::Integer: {
      auto x =
          r.integer(v, what, static_cast<std::int64_t>(p.min), static_cast<std::int64_t>(p.max));
      if (!x) return false;
      if (p.min_exclusive && static_cast<double>(*x) == p.min) {
        r.error(v, "'" + what + "' must be > " + format_number(p.min));
        return false;
      }
      p.set(config, static_cast<double>(*x));
      return true;
    }
    case ParamKind::Boolean: {
      auto x = r.boolean(v, what);
      if (!x) return false;
      p.set(config, *x ? 1.0 : 0.0);
      return true;
    }
    case ParamKind::Choice: {
      auto s = r.string(v, what);
      if (!s) return false;
      for (std::size_t i = 0; i < p.choices.size(); ++i) {
        if (p.choices[i] == *s) {
          p.set(config, static_cast<double>(i));
          return true;
        }
      }
      std::string msg = "unknown value '" + *s + "' for '" + what + "'";
      if (auto c = closest_match(*s, p.choices)) msg += "; did you mean '" + std::string(*c) + "'?";
      r.error(v, msg + " (valid: " + join(p.choices) + ")");
      return false;
    }
  }
  return false;
}

}  // namespace

PlannerChoice read_planner(Reader& r, const YAML::Node& block, const PlannerChoice& base) {
  PlannerChoice choice = base;
  planner::PlannerConfig& config = choice.config;
  if (!r.expect_map(block, "'planner'")) return choice;

  std::vector<std::string_view> type_names(planner::planner_type_names().begin(),
                                           planner::planner_type_names().end());
  type_names.push_back(kExternalPlannerType);
  if (const YAML::Node t = block["type"]; t.IsDefined()) {
    if (auto name = r.string(t, "planner.type")) {
      if (*name == kExternalPlannerType) {
        if (!base.external) {
          config = planner::default_planner_config(planner::PlannerType::Straight);
          choice.external = true;
        }
      } else if (auto type = planner::planner_type_from_string(*name)) {
        if (*type != base.config.type || base.external)
          config = planner::default_planner_config(*type);
        choice.external = false;
      } else {
        std::string msg = "unknown planner type '" + *name + "'";
        if (auto c = closest_match(*name, type_names))
          msg += "; did you mean '" + std::string(*c) + "'?";
        r.error(t, msg + " (valid: " + join(type_names) + ")");
      }
    }
  }

  std::vector<std::string_view> all_keys{"type"};
  std::vector<std::string> groups;  // "weights" for "weights.goal"
  for (const ParamDesc& p : planner::planner_params()) {
    all_keys.push_back(p.key);
    if (auto dot = p.key.find('.'); dot != std::string_view::npos) {
      const std::string g(p.key.substr(0, dot));
      if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    }
  }
  for (const std::string& g : groups) all_keys.push_back(g);
  for (std::string_view k : obstacle_input_keys()) all_keys.push_back(k);  // sensor_reader.cpp

  std::vector<Leaf> leaves;
  std::set<std::string> seen;
  flatten(r, block, "", leaves, seen);
  std::map<std::string, YAML::Node> written;  // key -> value node, for locating problems
  std::set<std::string> in_error;
  for (const Leaf& leaf : leaves) {
    if (leaf.key == "type" || is_obstacle_input_key(leaf.key)) continue;  // read elsewhere
    const ParamDesc* p = find_param(leaf.key);
    if (choice.external && p != nullptr && leaf.key != "rate" && leaf.key != "vmax") {
      r.error(leaf.key_node, "'planner." + leaf.key +
                                 "' does not apply to an external planner (it takes rate and "
                                 "vmax alone: the setpoints come from Python)");
      in_error.insert(leaf.key);
      continue;
    }
    if (p == nullptr) {
      if (is_group(leaf.key)) {
        r.error(leaf.value,
                "expected a map for 'planner." + leaf.key + "', got " + describe_node(leaf.value));
      } else {
        std::string msg = "unknown planner key '" + leaf.key + "'";
        if (auto c = closest_match(leaf.key, all_keys))
          msg += "; did you mean '" + std::string(*c) + "'?";
        r.error(leaf.key_node, msg);
      }
      in_error.insert(leaf.key);
      continue;
    }
    written[leaf.key] = leaf.value;
    if (!apply(r, *p, leaf.value, config)) in_error.insert(leaf.key);
  }

  for (const planner::ConfigProblem& problem : planner::validate_planner_config(config)) {
    if (in_error.count(problem.key)) continue;  // already reported with its own bound
    const std::string what = problem.key.empty() ? "the planner config" : "planner." + problem.key;
    auto it = written.find(problem.key);
    r.error(
        it != written.end() ? it->second : block,
        "invalid " +
            std::string(choice.external ? kExternalPlannerType : planner::to_string(config.type)) +
            " planner: " + what + ": " + problem.message);
  }
  return choice;
}

}  // namespace cmasim::loader
