#include <gtest/gtest.h>

#include "cmasim/render/trails.hpp"

namespace cmasim::render {
namespace {

TEST(Trails, RingBufferKeepsTheNewestPointsInOrderAtItsInterval) {
  Trails trails(2, 3, 0.1);
  SimState s;
  s.drones.resize(2);
  // 120 Hz for 0.5 s: samples due at t = 0, 0.1, ..., 0.5 (6 samples), capacity 3.
  for (int tick = 0; tick <= 60; ++tick) {
    s.t = tick / 120.0;
    s.drones[0].p_WB = Vec3(s.t, 0, 0);
    s.drones[1].p_WB = Vec3(0, s.t, 0);
    trails.observe(s);
  }
  ASSERT_EQ(trails.size(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(trails.point(0, i).x(), 0.3 + 0.1 * i, 1e-9) << i;
    EXPECT_NEAR(trails.point(1, i).y(), 0.3 + 0.1 * i, 1e-9) << i;
  }
  trails.clear();
  EXPECT_EQ(trails.size(), 0);
}

}  // namespace
}  // namespace cmasim::render
