// BitRound (core/bit_round.h) against an oracle in double arithmetic: the nearest multiple of
// the value's ulp at B mantissa bits, ties to even.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <random>

#include "mscale/core/bit_round.h"

using namespace mscale;

namespace {
/// The oracle: v = m 2^e with 1 <= |m| < 2 keeps B fraction bits of m, so the result is a
/// multiple of q = 2^(e - B); std::nearbyint rounds half to even in the default mode.
float oracle(float v, int keepBits) {
  int e;
  std::frexp(double(v), &e);  // v = f 2^e with 0.5 <= |f| < 1
  const double q = std::ldexp(1.0, e - 1 - keepBits);
  const double r = std::nearbyint(double(v) / q) * q;
  return float(r);  // exactly representable: at most B + 1 significant bits
}

uint32_t bits(float v) {
  uint32_t u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}
}  // namespace

TEST(BitRound, IsTheNearestValueWithBMantissaBitsTiesToEven) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> mantissa(-2, 2);
  std::uniform_int_distribution<int> exponent(-60, 60);
  for (int keep : {1, 5, 10, 12, 16, 22}) {
    for (int i = 0; i < 20000; ++i) {
      const float v = float(std::ldexp(mantissa(rng), exponent(rng)));
      const float r = bitRound(v, keep);
      ASSERT_EQ(bits(r), bits(oracle(v, keep))) << v << " at " << keep << " bits";
      ASSERT_LE(std::fabs(double(r) - double(v)), std::ldexp(std::fabs(double(v)), -(keep + 1))) << v;
    }
  }
  // Ties: 1 + 2^-11 lies halfway between 1 and 1 + 2^-10 at 10 bits and goes to the even 1;
  // 1 + 3 * 2^-11 goes up to the even 1 + 2^-9.
  EXPECT_EQ(bitRound(1.0f + 0x1p-11f, 10), 1.0f);
  EXPECT_EQ(bitRound(1.0f + 3 * 0x1p-11f, 10), 1.0f + 0x1p-9f);
  // A carry into the exponent: just below 2 rounds to 2.
  EXPECT_EQ(bitRound(std::nextafter(2.0f, 0.0f), 8), 2.0f);
}

TEST(BitRound, LeavesNonFiniteValuesAndNeverMakesAFiniteOneInfinite) {
  EXPECT_TRUE(std::isnan(bitRound(NAN, 8)));
  EXPECT_EQ(bitRound(INFINITY, 8), INFINITY);
  EXPECT_EQ(bitRound(-INFINITY, 8), -INFINITY);
  const float r = bitRound(FLT_MAX, 8);
  EXPECT_TRUE(std::isfinite(r));
  EXPECT_LE(FLT_MAX - r, std::ldexp(FLT_MAX, -8));
  EXPECT_EQ(bits(bitRound(-0.0f, 8)), bits(-0.0f));
  EXPECT_EQ(bitRound(0.1f, 0), 0.1f) << "0 bits: unchanged";
  EXPECT_EQ(bitRound(0.1f, 23), 0.1f) << "23 bits: every bit kept";
}
