// Output fields are what printf("%.*f") writes: correctly rounded, halfway cases to even, no
// negative zero. Checked against snprintf on random values of every magnitude the files hold.
#include "output/fixed_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cmasim/spec/rng.hpp"

namespace cmasim {
namespace {

std::string fixed(double v, int decimals) {
  char buf[48];
  return std::string(buf, format_fixed(buf, v, decimals));
}

std::string printf_fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  // printf keeps the sign of a value that rounds to zero; the files do not.
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

TEST(FixedFormat, EqualsPrintfOnRandomValues) {
  Xoshiro256 rng(20261218, 1);
  int checked = 0;
  for (int i = 0; i < 300000; ++i) {
    // Magnitudes from 1e-10 to 1e12, both signs; decimals as the files use them.
    const double mag = std::pow(10.0, rng.uniform(-10.0, 12.0));
    const double v = rng.uniform01() < 0.5 ? -mag : mag;
    for (int decimals : {2, 6, 9}) {
      ASSERT_EQ(fixed(v, decimals), printf_fixed(v, decimals)) << v << " at " << decimals;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 900000);
}

TEST(FixedFormat, HalfwayCasesRoundToEvenLikePrintf) {
  // Exactly representable halves: the hand-written formatter rounded these up.
  EXPECT_EQ(fixed(0.125, 2), "0.12");
  EXPECT_EQ(fixed(0.375, 2), "0.38");
  EXPECT_EQ(fixed(-2.5, 0), "-2");
  EXPECT_EQ(fixed(1.0000005, 6), printf_fixed(1.0000005, 6));
}

TEST(FixedFormat, NoNegativeZeroAndWideValuesStayShort) {
  EXPECT_EQ(fixed(-0.0, 6), "0.000000");
  EXPECT_EQ(fixed(-1e-9, 6), "0.000000");
  EXPECT_EQ(fixed(-4e-7, 6), "0.000000");
  EXPECT_EQ(fixed(-6e-7, 6), "-0.000001");
  EXPECT_EQ(fixed(12.5, 9), "12.500000000");
  EXPECT_EQ(fixed(1e300, 9), "1e+300");
  EXPECT_EQ(fixed(std::nan(""), 6), "nan");
  EXPECT_EQ(fixed(-INFINITY, 6), "-inf");
  char buf[32];
  EXPECT_EQ(std::string(buf, format_int(buf, -1234567890123LL)), "-1234567890123");
}

}  // namespace
}  // namespace cmasim
