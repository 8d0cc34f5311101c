// The guidance's compiler step in the loader (spec/guidance.hpp): a world whose goals a guided
// drone cannot occupy or reach is refused at the goal's file:line:col with the reason, every
// community's problem at once; a grid past its bound is refused at the planner, allocating
// nothing; a good world carries one field per community goal.
#include <gtest/gtest.h>

#include "cmasim/spec/guidance.hpp"
#include "test_util.hpp"

namespace cmasim::test {
namespace {

TEST(GuidanceErrors, UnoccupiableAndUnreachableGoalsAreErrorsAtTheGoal) {
  // Line 10: a goal inside the shelf (line 8). Line 12: a goal inside a room closed by the walls
  // of lines 5-7 and the arena. Both are reported, each at its own `goal`.
  const std::string yaml = R"(name: t
duration: 10
arena: {size: [20, 12, 3]}
obstacles:
  - {shape: box, size: [0.3, 4, 3], position: [14, 2, 1.5], mass: 0}
  - {shape: box, size: [0.3, 4, 3], position: [18, 2, 1.5], mass: 0}
  - {shape: box, size: [4.3, 0.3, 3], position: [16, 4, 1.5], mass: 0}
  - {shape: box, size: [1, 6, 3], position: [8, 6, 1.5], mass: 0}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [2, 6, 1.5], goal: [8, 6, 1.5]}
  - {name: b, model: crazyflie2, count: 1, start: [2, 9, 1.5],
     goal: [16, 2, 1.5]}
planner: {type: cma}
)";
  Diagnostics diag;
  EXPECT_EQ(load_text(yaml, diag), nullptr);
  EXPECT_TRUE(has_error(diag, 10, 70, "closer than the drone's bounding radius")) << dump(diag);
  EXPECT_TRUE(has_error(diag, 12, 12, "cannot be reached")) << dump(diag);
}

TEST(GuidanceErrors, AGridPastItsBoundIsAnErrorAtThePlanner) {
  const std::string yaml = R"(name: t
duration: 10
arena: {size: [200, 200, 50]}
obstacles:
  - {shape: box, size: [1, 1, 1], position: [50, 50, 10], mass: 0}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [2, 6, 1.5], goal: [180, 6, 1.5],
     planner: {type: cma, guidance_cell: 0.05}}
)";
  Diagnostics diag;
  EXPECT_EQ(load_text(yaml, diag), nullptr);
  EXPECT_NE(dump(diag).find("guidance: community 'a': the guidance grid"), std::string::npos)
      << dump(diag);
  EXPECT_NE(dump(diag).find("use a larger guidance_cell"), std::string::npos) << dump(diag);
}

TEST(GuidanceErrors, AGoodWorldSharesOneFieldPerCommunityGoal) {
  Diagnostics diag;
  const auto w =
      load_world_file(std::string(CMASIM_SOURCE_DIR) + "/worlds/warehouse.yaml", {}, diag);
  ASSERT_TRUE(w) << dump(diag);
  ASSERT_TRUE(w->guidance);
  EXPECT_EQ(w->guidance->set.field_count(), 2u);  // two communities, two goals
  EXPECT_EQ(w->guidance->set.grid_count(), 1u);   // one model, one grid
  for (std::size_t i = 0; i < w->drones.size(); ++i)
    EXPECT_NE(w->guidance->drone_field[i], nullptr) << i;
  // Straight guidance, or a world without static obstacles, needs none.
  Diagnostics d2;
  const auto plain =
      load_world_file(std::string(CMASIM_SOURCE_DIR) + "/worlds/dynamic_field.yaml", {}, d2);
  ASSERT_TRUE(plain) << dump(d2);
  ASSERT_TRUE(plain->guidance);
  EXPECT_EQ(plain->guidance->set.field_count(), 0u);
}

}  // namespace
}  // namespace cmasim::test
