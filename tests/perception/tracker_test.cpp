// The tracker: velocity estimates of a moving object, gating, coasting, multi-sensor views.
#include <gtest/gtest.h>

#include "cmasim/perception/tracker.hpp"
#include "cmasim/spec/rng.hpp"

namespace cmasim::perception {
namespace {

TEST(Tracker, EstimatesTheVelocityOfAMovingObject) {
  Tracker t;
  const Vec3 v(0.8, -0.3, 0.0);
  Xoshiro256 r(1, 2);
  for (int k = 0; k < 60; ++k) {
    const double time = k / 30.0;
    Detection d[2];
    d[0].p_W = Vec3(0.5, 0.5, 0.1) + v * time +
               Vec3(r.uniform(-0.003, 0.003), r.uniform(-0.003, 0.003), 0);
    d[0].radius = 0.05;
    d[1].p_W = Vec3(2.0, 1.0, 0.1);  // a static one
    d[1].radius = 0.05;
    t.update(d, time);
    if (k > 0) {
      EXPECT_EQ(d[0].track, 0);
      EXPECT_EQ(d[1].track, 1);
    }
  }
  ASSERT_EQ(t.tracks().size(), 2u);
  EXPECT_NEAR((t.tracks()[0].v_W - v).norm(), 0.0, 0.08);
  EXPECT_NEAR(t.tracks()[1].v_W.norm(), 0.0, 0.02);
  EXPECT_TRUE(t.tracks()[0].confirmed);
}

TEST(Tracker, OutsideTheGateStartsANewTrackAndUnseenTracksAreDropped) {
  Tracker t;
  Detection a;
  a.p_W = Vec3(1, 1, 0);
  a.radius = 0.05;
  t.update(std::span(&a, 1), 0.0);
  Detection b;
  b.p_W = Vec3(1.5, 1, 0);  // 0.5 m away: beyond the 0.15 m gate
  b.radius = 0.05;
  t.update(std::span(&b, 1), 0.1);
  EXPECT_EQ(b.track, 1);
  EXPECT_EQ(t.tracks().size(), 2u);
  t.update(std::span(&b, 1), 0.55);  // track 0 unseen for 0.55 s > 0.5 s, track 1 for 0.45 s
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(t.tracks()[0].id, 1);
}

TEST(Tracker, TwoSensorsSeeingOneObjectGiveOneTrack) {
  Tracker t;
  for (int k = 0; k < 5; ++k) {
    Detection d[2];
    d[0].p_W = Vec3(1.0, 1.0, 0);
    d[1].p_W = Vec3(1.006, 0.996, 0);
    d[0].radius = d[1].radius = 0.1;
    t.update(d, k / 30.0);
    EXPECT_EQ(d[0].track, d[1].track);
  }
  EXPECT_EQ(t.tracks().size(), 1u);
}

}  // namespace
}  // namespace cmasim::perception
