// The run-size limits: the row-size bounds match rows written the way trajectory_writer.cpp
// writes them, and worlds just under and over the limits load and fail as documented.
#include "loader/run_size.hpp"

#include <gtest/gtest.h>

#include <string>

#include "test_util.hpp"

namespace cmasim {
namespace {

// The narrowest possible rows, written by hand in the writer's column formats.
const std::string kZero6 = "0.000000", kZero9 = "0.000000000";

TEST(RunSize, TrajectoryRowBoundIsTheNarrowestRow) {
  std::string row = kZero9 + ",0,alpha";
  for (int i = 0; i < 3; ++i) row += "," + kZero6;  // x y z
  for (int i = 0; i < 4; ++i) row += "," + kZero9;  // quaternion
  for (int i = 0; i < 9; ++i) row += "," + kZero6;  // v, w, setpoint
  row += ",0";                                      // status
  for (int i = 0; i < 4; ++i) row += ",0.00";       // rpm
  row += "\n";
  EXPECT_EQ(loader::min_trajectory_row_bytes(5, 4, 4), row.size());
  // A 3-rotor model in a world whose widest model has 6 rotors leaves 3 empty columns.
  std::string short_row = row.substr(0, row.size() - 1 - 5) + ",,,\n";
  EXPECT_EQ(loader::min_trajectory_row_bytes(5, 6, 3), short_row.size());
}

TEST(RunSize, ObstacleRowBoundIsTheNarrowestRow) {
  std::string row = kZero9 + ",0";
  for (int i = 0; i < 6; ++i) row += "," + kZero6;  // position, velocity
  for (int i = 0; i < 4; ++i) row += "," + kZero9;  // quaternion
  for (int i = 0; i < 3; ++i) row += "," + kZero6;  // angular velocity
  row += "\n";
  EXPECT_EQ(loader::min_obstacle_row_bytes(), row.size());
}

// One crazyflie2 (4 rotors, 194-byte rows for community "a") at physics = record = 100 Hz:
// output = (100 D + 1) * 194 bytes, so 100 GB is reached at D = 5.155e6 s; steps = 100 D stay
// under 1e9.
std::string one_drone_world(double duration) {
  return "duration: " + std::to_string(duration) +
         "\nphysics: {rate: 100}\nrecord: {rate: 100}\narena: {size: [4, 4, 4]}\n"
         "planner: {type: straight, rate: 50}\n"
         "communities:\n  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], "
         "goal: [3, 3, 3]}\n";
}

TEST(RunSize, OutputLimitIsAt100GB) {
  Diagnostics ok;
  EXPECT_NE(test::load_text(one_drone_world(5.1e6), ok), nullptr) << test::dump(ok);
  Diagnostics refused;
  EXPECT_EQ(test::load_text(one_drone_world(5.2e6), refused), nullptr);
  EXPECT_TRUE(test::has_error(refused, 3, 9, "the run would write at least 101 GB"))
      << test::dump(refused);
}

TEST(RunSize, StepLimitAppliesToTheDurationOverride) {
  // The default world at 240 Hz: 1e9 steps are 4.17e6 s.
  Diagnostics ok;
  LoadOptions fits;
  fits.duration = 4.1e6;
  // 5 drones and 20 obstacles at 60 Hz over 4.1e6 s would write ~1.8 TB: refused for size.
  EXPECT_EQ(load_default_world(fits, ok), nullptr);
  EXPECT_FALSE(test::has_error(ok, 6, 11, "physics steps")) << test::dump(ok);
  Diagnostics refused;
  LoadOptions too_long;
  too_long.duration = 4.2e6;
  EXPECT_EQ(load_default_world(too_long, refused), nullptr);
  EXPECT_TRUE(test::has_error(refused, 6, 11, "the run would take 1.008e+09 physics steps"))
      << test::dump(refused);
}

}  // namespace
}  // namespace cmasim
