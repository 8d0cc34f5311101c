// Flight-quality figures (engine/src/output/flight_metrics.hpp) against hand-computed values.
#include "output/flight_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace cmasim::flight {
namespace {

const double kErr = std::sqrt(1.04) - 1.0 + 1e-12;  // the documented bound, 1.98 %

TEST(QuantileHistogram, ErrorBoundIsTheDocumentedOne) {
  EXPECT_NEAR(QuantileHistogram::max_relative_error(), 0.0198, 1e-4);
  // The bins cover [kLo, kHi].
  EXPECT_GE(QuantileHistogram::kLo * std::pow(QuantileHistogram::kRatio, QuantileHistogram::kBins),
            QuantileHistogram::kHi);
}

TEST(QuantileHistogram, EmptyIsNaN) {
  QuantileHistogram h;
  EXPECT_TRUE(std::isnan(h.quantile(0.5)));
  EXPECT_EQ(h.count(), 0);
}

TEST(QuantileHistogram, OneValueIsExact) {
  QuantileHistogram h;
  h.add(0.37);
  EXPECT_EQ(h.quantile(0.5), 0.37);  // clamped to the exact min and max
  EXPECT_EQ(h.quantile(0.95), 0.37);
}

TEST(QuantileHistogram, NearestRankOfOneToHundred) {
  QuantileHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(i);
  // Ranks 50 and 95 hold the values 50 and 95.
  EXPECT_NEAR(h.quantile(0.5), 50.0, 50.0 * kErr);
  EXPECT_NEAR(h.quantile(0.95), 95.0, 95.0 * kErr);
  EXPECT_NEAR(h.quantile(1.0), 100.0, 100.0 * kErr);
  EXPECT_NEAR(h.quantile(0.0), 1.0, kErr);
  EXPECT_LE(h.quantile(1.0), 100.0);  // never outside the exact range
  EXPECT_GE(h.quantile(0.0), 1.0);
}

TEST(QuantileHistogram, RelativeErrorHoldsAcrossTheRange) {
  for (double x = 1e-4; x < 1e3; x *= 1.37) {
    QuantileHistogram h;
    h.add(x);
    h.add(10.0 * x);  // the median (rank 1) is x, not clamped by a single value
    EXPECT_NEAR(h.quantile(0.5), x, x * kErr) << x;
  }
}

TEST(QuantileHistogram, TinyHugeAndInvalidSamples) {
  QuantileHistogram h;
  h.add(0.0);
  h.add(1e-9);
  h.add(NAN);
  h.add(-1.0);
  EXPECT_EQ(h.count(), 2);
  EXPECT_LE(h.quantile(0.5), 1e-9);  // below kLo: clamped to the exact range
  h.add(5e6);
  EXPECT_EQ(h.quantile(1.0), 5e6);
}

TEST(QuantileHistogram, MergeEqualsPooling) {
  QuantileHistogram a, b, all;
  for (int i = 1; i <= 50; ++i) {
    a.add(0.1 * i);
    all.add(0.1 * i);
  }
  for (int i = 51; i <= 120; ++i) {
    b.add(0.1 * i);
    all.add(0.1 * i);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  for (double q : {0.1, 0.5, 0.9, 0.95}) EXPECT_EQ(a.quantile(q), all.quantile(q));
}

TEST(DroneFlight, ConstantAccelerationHasNoJerk) {
  DroneFlight f;
  const Vec3 a(0.3, -0.4, 0.0);  // |a| = 0.5
  for (int k = 0; k <= 600; ++k) f.add_velocity(k / 60.0, a * (k / 60.0));
  EXPECT_EQ(f.accel().count(), 600);
  EXPECT_EQ(f.jerk().count(), 599);
  EXPECT_NEAR(quantiles(f.accel()).median, 0.5, 1e-9);  // all equal: exact
  EXPECT_LT(quantiles(f.jerk()).p95, 1e-4);
}

TEST(DroneFlight, SinusoidQuantiles) {
  // v = A sin(w t) x: |a| = A w |cos(w t)|, |jerk| = A w^2 |sin(w t)|. For a phase uniform over
  // whole periods, P(|cos| <= c) = 1 - (2/pi) acos(c): the median is cos(pi/4), the p95
  // cos(0.025 pi).
  const double A = 0.8, w = 2.0;
  DroneFlight f;
  const double period = 2.0 * std::numbers::pi / w;
  const int n = static_cast<int>(std::round(20 * period * 600));  // 20 periods at 600 Hz
  for (int k = 0; k <= n; ++k) {
    const double t = k / 600.0;
    f.add_velocity(t, Vec3(A * std::sin(w * t), 0.0, 0.0));
  }
  const Quantiles qa = quantiles(f.accel()), qj = quantiles(f.jerk());
  const double med = std::cos(std::numbers::pi / 4), p95 = std::cos(0.025 * std::numbers::pi);
  EXPECT_NEAR(qa.median, A * w * med, A * w * med * (kErr + 0.005));
  EXPECT_NEAR(qa.p95, A * w * p95, A * w * p95 * (kErr + 0.005));
  EXPECT_NEAR(qj.median, A * w * w * med, A * w * w * med * (kErr + 0.005));
  EXPECT_NEAR(qj.p95, A * w * w * p95, A * w * w * p95 * (kErr + 0.005));
}

TEST(DroneFlight, UnevenSampleTimesUseTheRealIntervals) {
  DroneFlight f;
  // v = t^2 (x): a = 2 t, jerk = 2. Samples at irregular times.
  const double ts[] = {0.0, 0.01, 0.035, 0.05, 0.09, 0.1, 0.13};
  for (double t : ts) f.add_velocity(t, Vec3(t * t, 0, 0));
  // Central differences of t^2 are exact: a at the midpoint = t_k + t_{k-1}; jerk exactly 2.
  EXPECT_NEAR(f.jerk().min(), 2.0, 1e-9);
  EXPECT_NEAR(f.jerk().max(), 2.0, 1e-9);
}

TEST(DroneFlight, SharpTurnFraction) {
  DroneFlight f;
  const double vmax = 2.0;
  auto dir = [](double deg) {
    return Vec3(std::cos(deg * std::numbers::pi / 180), std::sin(deg * std::numbers::pi / 180), 0);
  };
  // Nine turns of 30 degrees and one of 50 degrees.
  double heading = 0.0;
  for (int k = 0; k < 9; ++k) {
    f.add_setpoint_update(dir(heading), dir(heading + 30), vmax);
    heading += 30;
  }
  f.add_setpoint_update(dir(heading), dir(heading + 50), vmax);
  // Setpoints below 0.1 vmax (0.2 m/s) do not count, whatever their turn.
  f.add_setpoint_update(0.15 * dir(0), 0.15 * dir(180), vmax);
  f.add_setpoint_update(Vec3::Zero(), dir(90), vmax);
  EXPECT_EQ(f.turn_updates(), 10);
  EXPECT_EQ(f.sharp_turns(), 1);
  EXPECT_DOUBLE_EQ(f.sharp_turn_fraction(), 0.1);
  // Exactly 45 degrees is not more than 45.
  DroneFlight g;
  g.add_setpoint_update(dir(0), 3.0 * dir(44.999), vmax);
  EXPECT_EQ(g.sharp_turns(), 0);
  EXPECT_TRUE(std::isnan(DroneFlight().sharp_turn_fraction()));
}

TEST(SpeedEfficiency, IsStraightDistanceOverVmaxTime) {
  EXPECT_DOUBLE_EQ(speed_efficiency(10.0, 1.0, 12.5), 0.8);
  EXPECT_DOUBLE_EQ(speed_efficiency(30.0, 2.0, 20.0), 0.75);
  EXPECT_TRUE(std::isnan(speed_efficiency(10.0, 1.0, -1.0)));
}

TEST(FlockOrder, HandComputedSamples) {
  FlockOrder f;
  // Sample 1: two members at right angles, both at vmax, one colliding pair.
  const std::vector<Vec3> s1 = {Vec3(1, 0, 0), Vec3(0, 1, 0)};
  f.add(s1, 1.0, 1);
  EXPECT_NEAR(f.phi_corr(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(f.phi_vel(), 1.0);
  EXPECT_DOUBLE_EQ(f.phi_coll(), 1.0);
  // Sample 2 (vmax 2): pairwise cosines 1, -1, -1 -> -1/3; speeds 1, 1, 2 -> 2/3 of vmax; no
  // collision among 3 pairs.
  const std::vector<Vec3> s2 = {Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(-2, 0, 0)};
  f.add(s2, 2.0, 0);
  EXPECT_NEAR(f.phi_corr(), 0.5 * (0.0 - 1.0 / 3.0), 1e-15);
  EXPECT_NEAR(f.phi_vel(), 0.5 * (1.0 + 2.0 / 3.0), 1e-15);
  EXPECT_NEAR(f.phi_coll(), 0.5, 1e-15);
}

TEST(FlockOrder, HoveringMembersLeaveOnlyCorrelationOut) {
  FlockOrder f;
  const std::vector<Vec3> s = {Vec3(1, 0, 0), Vec3(0.8, 0.6, 0), Vec3(0.01, 0, 0)};
  f.add(s, 1.0, 0);
  EXPECT_NEAR(f.phi_corr(), 0.8, 1e-15);                      // the two moving members only
  EXPECT_NEAR(f.phi_vel(), (1.0 + 1.0 + 0.01) / 3.0, 1e-15);  // every member
  EXPECT_TRUE(std::isnan(FlockOrder().phi_corr()));
}

}  // namespace
}  // namespace cmasim::flight
