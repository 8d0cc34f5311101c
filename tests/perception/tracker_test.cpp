// The tracker: velocity estimates of a moving object, gating, coasting, multi-sensor views.
#include <gtest/gtest.h>

#include <algorithm>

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

// Depth noise moves a static obstacle's blob by millimetres from frame to frame. The reported
// velocity must stay zero (the 99 % significance test lets about 1 % of the frames through;
// allowed: 3 %), although the alpha-beta filter's own velocity wanders.
TEST(Tracker, AStaticObstacleSeenThroughNoiseReportsNoVelocity) {
  Tracker t;
  Xoshiro256 r(7, 3);
  // Roughly normal, sigma 3 mm: the sum of 12 uniforms on [-3, 3] mm, scaled.
  const auto noise = [&] {
    double s = 0;
    for (int k = 0; k < 12; ++k) s += r.uniform(-0.003, 0.003);
    return s * 0.5;  // sum of 12 U(-a, a) has sigma 2a: 6 mm, halved
  };
  int moving = 0, frames = 0;
  double filter_max = 0.0;
  for (int k = 0; k < 300; ++k) {
    Detection d;
    d.p_W = Vec3(1.0 + noise(), 2.0 + noise(), 0.1);
    d.radius = 0.05;
    t.update(std::span(&d, 1), k / 30.0);
    ASSERT_EQ(t.tracks().size(), 1u);
    if (k < 4) continue;
    ++frames;
    moving += t.tracks()[0].v_W.norm() > 0.0;
    filter_max = std::max(filter_max, t.tracks()[0].v_filter_W.norm());
  }
  EXPECT_LE(moving, 0.03 * frames) << moving << " of " << frames;
  EXPECT_GT(filter_max, 0.02);  // what the planner saw before: centimetres a second
}

// A ball rolling at 0.2 m/s through millimetres of noise: reported as moving once a window is
// full, in every frame after, within 0.05 m/s (the filter's own noise).
TEST(Tracker, ASlowBallIsReportedOnceAWindowIsFull) {
  Tracker t;
  Xoshiro256 r(9, 4);
  const Vec3 v(0.2, 0.05, 0.0);
  for (int k = 0; k < 3 * kVelocityWindow; ++k) {
    const double time = k / 30.0;
    Detection d;
    d.p_W = Vec3(1.0, 1.0, 0.1) + v * time +
            Vec3(r.uniform(-0.003, 0.003), r.uniform(-0.003, 0.003), 0.0);
    d.radius = 0.05;
    t.update(std::span(&d, 1), time);
    if (k + 1 >= kVelocityWindow) {
      EXPECT_GT(t.tracks()[0].v_W.norm(), 0.0) << "frame " << k;
      EXPECT_NEAR((t.tracks()[0].v_W - v).norm(), 0.0, 0.05) << "frame " << k;
    }
  }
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
