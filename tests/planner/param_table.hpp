#pragma once
// The planner-key table of docs/world-format.md, generated from planner::planner_params(): the
// doc test compares the file's table with this text, and planner_param_table (the executable)
// prints it for tools/update-docs.sh.
#include <charconv>
#include <cmath>
#include <string>

#include "cmasim/planner/config.hpp"

namespace cmasim::planner {

inline std::string format_param_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

inline std::string format_param_value(const ParamDesc& p, double v) {
  switch (p.kind) {
    case ParamKind::Boolean:
      return v != 0.0 ? "true" : "false";
    case ParamKind::Choice:
      return std::string(p.choices[static_cast<std::size_t>(v)]);
    case ParamKind::Number:
    case ParamKind::Integer:
      break;
  }
  return format_param_number(v);
}

inline std::string format_param_allowed(const ParamDesc& p) {
  switch (p.kind) {
    case ParamKind::Boolean:
      return "true, false";
    case ParamKind::Choice: {
      std::string s;
      for (std::string_view c : p.choices) s += (s.empty() ? "`" : ", `") + std::string(c) + "`";
      return s;
    }
    case ParamKind::Number:
    case ParamKind::Integer:
      break;
  }
  return std::string(p.min_exclusive ? "(" : "[") + format_param_number(p.min) + ", " +
         format_param_number(p.max) + (std::isinf(p.max) ? ")" : "]");
}

inline const char* param_kind_name(ParamKind k) {
  switch (k) {
    case ParamKind::Number:
      return "number";
    case ParamKind::Integer:
      return "integer";
    case ParamKind::Boolean:
      return "boolean";
    case ParamKind::Choice:
      return "choice";
  }
  return "?";
}

// One row per key of planner_params(), in its order; "default" is every type's default but
// cma-paper's, which has its own column.
inline std::string planner_param_table() {
  const PlannerConfig def = default_planner_config(PlannerType::Cma);
  const PlannerConfig paper = default_planner_config(PlannerType::CmaPaper);
  std::string t =
      "| key | type | unit | allowed | default | cma-paper default | meaning |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const ParamDesc& p : planner_params()) {
    const std::string d = format_param_value(p, p.get(def));
    const std::string dp = format_param_value(p, p.get(paper));
    t += "| `" + std::string(p.key) + "` | " + param_kind_name(p.kind) + " | " +
         std::string(p.unit) + " | " + format_param_allowed(p) + " | " + d + " | " +
         (dp == d ? std::string("same") : dp) + " | " + std::string(p.doc) + " |\n";
  }
  return t;
}

}  // namespace cmasim::planner
