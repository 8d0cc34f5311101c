#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "cmasim/planner/config.hpp"

namespace cmasim::planner {
namespace {

TEST(PlannerConfig, EveryTypeNameRoundTrips) {
  for (std::string_view name : planner_type_names()) {
    auto type = planner_type_from_string(name);
    ASSERT_TRUE(type.has_value()) << name;
    EXPECT_EQ(to_string(*type), name);
  }
  EXPECT_FALSE(planner_type_from_string("astar").has_value());
}

TEST(PlannerConfig, ParamTableKeysAreUniqueAndSetGetRoundTrips) {
  std::set<std::string_view> keys;
  PlannerConfig c;
  for (const ParamDesc& p : planner_params()) {
    EXPECT_TRUE(keys.insert(p.key).second) << p.key;
    const double v =
        p.kind == ParamKind::Number ? (p.min + std::min(p.max, p.min + 2.0)) / 2 + 0.25 : p.min;
    p.set(c, v);
    EXPECT_EQ(p.get(c), v) << p.key;
  }
}

TEST(PlannerConfig, DefaultsValidateAndOutOfRangeIsReported) {
  for (std::string_view name : planner_type_names()) {
    EXPECT_TRUE(
        validate_planner_config(default_planner_config(*planner_type_from_string(name))).empty());
  }
  PlannerConfig c = default_planner_config(PlannerType::Cma);
  c.vmax = -1;
  c.interpolation = 2;
  const auto problems = validate_planner_config(c);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].key, "vmax");
  EXPECT_EQ(problems[1].key, "interpolation");
}

TEST(PlannerConfig, PaperTypeSwitchesEveryExtensionOff) {
  const PlannerConfig c = default_planner_config(PlannerType::CmaPaper);
  EXPECT_FALSE(c.real_bodies || c.arrival || c.braking || c.stall_escape || c.surface_guard ||
               c.tie_break || c.goal_priority || c.goal_clearance || c.planar);
  const PlannerConfig d = default_planner_config(PlannerType::Cma);
  EXPECT_TRUE(d.real_bodies && d.arrival && d.braking && d.stall_escape && d.surface_guard &&
              d.tie_break && d.goal_priority && d.goal_clearance);
  EXPECT_EQ(c.motion_mode, MotionMode::Paper);
}

TEST(PlannerConfig, EveryKeyIsDocumented) {
  std::ifstream in(std::string(CMASIM_SOURCE_DIR) + "/docs/planner.md");
  ASSERT_TRUE(in) << "docs/planner.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  for (const ParamDesc& p : planner_params())
    EXPECT_NE(text.str().find("| `" + std::string(p.key) + "` | " + std::string(p.unit) + " |"),
              std::string::npos)
        << p.key << " has no row with its unit in docs/planner.md";
}

}  // namespace
}  // namespace cmasim::planner
