// YAML aliases in lists: an aliased obstacle is that obstacle again (read once), an aliased
// community repeats its name and is an error.
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace cmasim {
namespace {

TEST(Aliases, AnAliasedObstacleIsRepeated) {
  Diagnostics diag;
  const auto w = test::load_text(
      "duration: 1\narena: {size: [4, 4, 4]}\nobstacles:\n"
      "  - &o {shape: box, size: [0.2, 0.2, 0.2], position: [1, 1, 1], mass: 0}\n"
      "  - {shape: sphere, radius: 0.1, position: [3, 3, 3]}\n"
      "  - *o\n"
      "  - &r {random: {count: 2, radius: 0.1}}\n"
      "  - *r\n",
      diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  ASSERT_EQ(w->obstacles.size(), 7u);  // box, sphere, box, 2 + 2 random
  EXPECT_EQ(w->obstacles[2].shape, ShapeKind::Box);
  EXPECT_EQ(w->obstacles[2].p_WO, w->obstacles[0].p_WO);
  EXPECT_EQ(w->obstacles[2].loc.line, 4);  // the anchor's line: yaml-cpp keeps no alias position
  // A repeated random block is a block of its own, with its own draw.
  EXPECT_NE(w->obstacles[3].p_WO, w->obstacles[5].p_WO);
}

TEST(Aliases, AnAliasedCommunityIsAnError) {
  Diagnostics diag;
  const auto w = test::load_text(
      "duration: 1\narena: {size: [4, 4, 4]}\ncommunities:\n"
      "  - &c {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 3]}\n"
      "  - *c\n",
      diag);
  EXPECT_EQ(w, nullptr);
  EXPECT_TRUE(test::has_error(diag, 4, 5, "this community is given twice")) << test::dump(diag);
}

// Aliases of aliases: ten lines stand for 10^7 numbers. The node bound counts each alias as the
// nodes it repeats, so the file is refused from the parser's events, at the alias that crosses
// the bound, before any tree is built or walked (issue 26: a sweep spec like this reached 17.8 GB).
TEST(Aliases, AnAliasBombIsRefusedAtTheAlias) {
  std::string text =
      "duration: 1\narena: {size: [4, 4, 4]}\nplanner:\n  vmax: [&a [1,1,1,1,1,1,1,1,1,1]";
  for (char c = 'b'; c <= 'g'; ++c) {
    text += std::string(", &") + c + " [";
    for (int i = 0; i < 10; ++i) text += std::string(i ? "," : "") + "*" + static_cast<char>(c - 1);
    text += "]";
  }
  text += "]\n";
  Diagnostics diag;
  EXPECT_EQ(test::load_text(text, diag), nullptr);
  EXPECT_TRUE(test::has_error(diag, 4, 220, "this YAML alias takes the world file past 2000000"))
      << test::dump(diag);
}

TEST(Aliases, AnAliasInsideItsOwnAnchorIsAnError) {
  Diagnostics diag;
  EXPECT_EQ(
      test::load_text("duration: 1\narena: {size: [4, 4, 4]}\nplanner: {vmax: &a [1, *a]}\n", diag),
      nullptr);
  EXPECT_TRUE(test::has_error(diag, 3, 24, "this YAML alias refers to a node that contains it"))
      << test::dump(diag);
}

}  // namespace
}  // namespace cmasim
