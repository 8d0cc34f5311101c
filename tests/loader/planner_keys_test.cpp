// Planner blocks are read generically over planner::planner_params(): every row can be set,
// and every bound is enforced, so rows added later are covered without changing the loader.
#include <gtest/gtest.h>

#include <cmath>

#include "cmasim/planner/config.hpp"
#include "test_util.hpp"

namespace cmasim {
namespace {

using planner::ParamDesc;
using planner::ParamKind;

// `weights.goal: 2` written as the nested form `weights: {goal: 2}`.
std::string nested(std::string_view key, const std::string& value) {
  const auto dot = key.find('.');
  if (dot == std::string_view::npos) return std::string(key) + ": " + value;
  return std::string(key.substr(0, dot)) + ": {" + nested(key.substr(dot + 1), value) + "}";
}

std::string world_with(std::string_view type, const std::string& planner_entry) {
  return "duration: 1\narena: {size: [4, 4, 4]}\nphysics: {rate: 100000}\nplanner: {type: " +
         std::string(type) + ", " + planner_entry + "}\n";
}

// A valid value other than the default, as YAML text and as the number get() returns.
std::pair<std::string, double> other_value(const ParamDesc& p, double current) {
  switch (p.kind) {
    case ParamKind::Boolean:
      return {current != 0.0 ? "false" : "true", current != 0.0 ? 0.0 : 1.0};
    case ParamKind::Choice: {
      const std::size_t i = (static_cast<std::size_t>(current) + 1) % p.choices.size();
      return {std::string(p.choices[i]), static_cast<double>(i)};
    }
    case ParamKind::Integer: {
      const double v = current + 1 <= p.max ? current + 1 : current - 1;
      return {std::to_string(static_cast<long long>(v)), v};
    }
    case ParamKind::Number: {
      // Inside the bounds, away from the default: a quarter of the way up, or 1.5x.
      double v = std::isfinite(p.max) ? p.min + 0.25 * (p.max - p.min) : current * 1.5 + 0.25;
      if (v == current) v = std::isfinite(p.max) ? p.min + 0.75 * (p.max - p.min) : current + 1.0;
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      return {buf, std::strtod(buf, nullptr)};
    }
  }
  return {"0", 0.0};
}

TEST(PlannerKeys, EveryRowCanBeSetInNestedAndDottedForm) {
  ASSERT_FALSE(planner::planner_params().empty());
  for (const std::string_view type : planner::planner_type_names()) {
    const auto t = planner::planner_type_from_string(type);
    ASSERT_TRUE(t);
    const planner::PlannerConfig def = planner::default_planner_config(*t);
    for (const ParamDesc& p : planner::planner_params()) {
      const auto [text, value] = other_value(p, p.get(def));
      for (const bool dotted : {false, true}) {
        const std::string entry = dotted ? std::string(p.key) + ": " + text : nested(p.key, text);
        Diagnostics diag;
        const auto w = test::load_text(world_with(type, entry), diag);
        // A value can be valid alone and still fail the whole-config check (e.g. the sum of
        // the weights); then the error names the config, never an unknown key.
        if (!w) {
          for (const Diagnostic& d : diag.all())
            EXPECT_EQ(d.message.find("unknown"), std::string::npos) << entry << ": " << d.message;
          continue;
        }
        EXPECT_EQ(w->planner.type, *t);
        EXPECT_EQ(p.get(w->planner), value) << type << " " << entry;
        // Every other key keeps the type's default.
        for (const ParamDesc& q : planner::planner_params()) {
          if (q.key != p.key) {
            EXPECT_EQ(q.get(w->planner), q.get(def)) << type << " " << q.key;
          }
        }
      }
    }
  }
}

TEST(PlannerKeys, EveryBoundIsEnforcedAtTheValue) {
  for (const ParamDesc& p : planner::planner_params()) {
    std::vector<std::string> bad;
    if (p.kind == ParamKind::Number || p.kind == ParamKind::Integer) {
      if (std::isfinite(p.min)) bad.push_back(std::to_string(p.min - 1.0));
      if (p.min_exclusive) bad.push_back(std::to_string(p.min));
      if (std::isfinite(p.max)) bad.push_back(std::to_string(p.max + 1.0));
      bad.push_back("[1, 2]");
      bad.push_back(".nan");
    } else if (p.kind == ParamKind::Boolean) {
      bad = {"2", "maybe", "[true]"};
    } else {
      bad = {"not-a-choice", "1"};
    }
    for (const std::string& v : bad) {
      Diagnostics diag;
      const std::string yaml = world_with("cma", nested(p.key, v));
      EXPECT_EQ(test::load_text(yaml, diag), nullptr) << yaml;
      bool named = false;
      for (const Diagnostic& d : diag.all()) {
        named = named || d.message.find("planner." + std::string(p.key)) != std::string::npos;
        EXPECT_EQ(d.loc.line, 4) << d.message;
      }
      EXPECT_TRUE(named) << yaml << test::dump(diag);
    }
  }
}

TEST(PlannerKeys, CommunityOverrideRule) {
  const std::string yaml =
      "duration: 1\narena: {size: [8, 8, 8]}\n"
      "planner: {type: cma, vmax: 2, allowance: 0.9}\n"
      "communities:\n"
      "  - {name: same, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [5, 5, 5],"
      " planner: {allowance: 0.3}}\n"
      "  - {name: typed-same, model: crazyflie2, count: 1, start: [2, 1, 1], goal: [5, 5, 5],"
      " planner: {type: cma, rate: 24}}\n"
      "  - {name: other, model: crazyflie2, count: 1, start: [3, 1, 1], goal: [5, 5, 5],"
      " planner: {type: straight, braking_distance: 2}}\n"
      "  - {name: inherit, model: crazyflie2, count: 1, start: [4, 1, 1], goal: [5, 5, 5]}\n";
  Diagnostics diag;
  const auto w = test::load_text(yaml, diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  const auto& c = w->communities;
  // No type, or the world's type: start from the world's config.
  EXPECT_EQ(c[0].planner.type, planner::PlannerType::Cma);
  EXPECT_DOUBLE_EQ(c[0].planner.vmax, 2.0);
  EXPECT_DOUBLE_EQ(c[0].planner.allowance, 0.3);
  EXPECT_DOUBLE_EQ(c[1].planner.vmax, 2.0);
  EXPECT_DOUBLE_EQ(c[1].planner.allowance, 0.9);
  EXPECT_DOUBLE_EQ(c[1].planner.rate, 24.0);
  // Another type: start from that type's defaults.
  const auto straight = planner::default_planner_config(planner::PlannerType::Straight);
  EXPECT_EQ(c[2].planner.type, planner::PlannerType::Straight);
  EXPECT_DOUBLE_EQ(c[2].planner.vmax, straight.vmax);
  EXPECT_DOUBLE_EQ(c[2].planner.braking_distance, 2.0);
  // No block: the world's config, located at the world's planner block.
  EXPECT_DOUBLE_EQ(c[3].planner.allowance, 0.9);
  EXPECT_EQ(c[3].planner_loc.line, 3);
  EXPECT_EQ(c[0].planner_loc.line, 5);
}

TEST(PlannerKeys, DefaultPlannerIsStraight) {
  Diagnostics diag;
  const auto w =
      test::load_text("duration: 1\narena: {size: [4, 4, 4]}\nplanner: {vmax: 3}\n", diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  EXPECT_EQ(w->planner.type, planner::PlannerType::Straight);
  EXPECT_DOUBLE_EQ(w->planner.vmax, 3.0);
}

// `type: external`: setpoints from Python. Only rate and vmax; inherited like any type, and
// a community naming a built-in type leaves it.
TEST(PlannerKeys, ExternalPlannerInheritanceAndKeys) {
  const std::string yaml =
      "duration: 1\narena: {size: [8, 8, 8]}\n"
      "planner: {type: external, rate: 24, vmax: 2}\n"
      "communities:\n"
      "  - {name: inherit, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [5, 5, 5]}\n"
      "  - {name: tuned, model: crazyflie2, count: 1, start: [2, 1, 1], goal: [5, 5, 5],"
      " planner: {vmax: 0.5}}\n"
      "  - {name: builtin, model: crazyflie2, count: 1, start: [3, 1, 1], goal: [5, 5, 5],"
      " planner: {type: straight}}\n"
      "  - {name: restated, model: crazyflie2, count: 1, start: [4, 1, 1], goal: [5, 5, 5],"
      " planner: {type: external}}\n";
  Diagnostics diag;
  const auto w = test::load_text(yaml, diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  EXPECT_TRUE(w->external_planner);
  const auto& c = w->communities;
  EXPECT_TRUE(c[0].external_planner);
  EXPECT_DOUBLE_EQ(c[0].planner.rate, 24.0);
  EXPECT_TRUE(c[1].external_planner);
  EXPECT_DOUBLE_EQ(c[1].planner.vmax, 0.5);
  EXPECT_DOUBLE_EQ(c[1].planner.rate, 24.0);
  EXPECT_FALSE(c[2].external_planner);
  EXPECT_EQ(c[2].planner.type, planner::PlannerType::Straight);
  EXPECT_DOUBLE_EQ(c[2].planner.vmax, 1.0);  // the straight defaults, not the world's
  EXPECT_TRUE(c[3].external_planner);
  EXPECT_DOUBLE_EQ(c[3].planner.vmax, 2.0);  // the same type: the world's config
  EXPECT_EQ(planner_name(c[0]), "external");
  EXPECT_EQ(planner_name(c[2]), "straight");

  // A built-in world default and an external community.
  Diagnostics d2;
  const auto w2 = test::load_text(
      "duration: 1\narena: {size: [8, 8, 8]}\nplanner: {type: cma, vmax: 3}\ncommunities:\n"
      "  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [5, 5, 5],"
      " planner: {type: external}}\n",
      d2);
  ASSERT_NE(w2, nullptr) << test::dump(d2);
  EXPECT_FALSE(w2->external_planner);
  EXPECT_TRUE(w2->communities[0].external_planner);
  EXPECT_DOUBLE_EQ(w2->communities[0].planner.vmax, 1.0);  // external's own defaults
}

TEST(PlannerKeys, ExternalPlannerRejectsEveryOtherKeyAtOnce) {
  Diagnostics diag;
  const auto w = test::load_text(
      "duration: 1\narena: {size: [4, 4, 4]}\n"
      "planner: {type: external, allowance: 1, weights: {goal: 2}, vmax: 0}\n",
      diag);
  EXPECT_EQ(w, nullptr);
  ASSERT_EQ(diag.error_count(), 3) << test::dump(diag);
  EXPECT_NE(diag.all()[0].message.find("'planner.allowance' does not apply to an external"),
            std::string::npos);
  EXPECT_NE(diag.all()[1].message.find("'planner.weights.goal' does not apply"), std::string::npos);
  EXPECT_NE(diag.all()[2].message.find("vmax"), std::string::npos);
}

}  // namespace
}  // namespace cmasim
