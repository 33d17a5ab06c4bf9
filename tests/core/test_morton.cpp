// Bit spreading (core/morton.h) against a loop that moves one bit at a time.
#include <gtest/gtest.h>

#include <random>

#include "mscale/core/morton.h"

using namespace mscale;

namespace {
uint64_t spreadOneByOne(uint64_t x, int bits, int stride) {
  uint64_t out = 0;
  for (int b = 0; b < bits; ++b) out |= ((x >> b) & 1) << (stride * b);
  return out;
}
}  // namespace

TEST(Morton, SpreadingMovesEachBitToItsPlace) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 100000; ++i) {
    const uint64_t x = rng();
    ASSERT_EQ(spreadBitsBy3(x), spreadOneByOne(x, 21, 3)) << std::hex << x;
    ASSERT_EQ(spreadBitsBy2(x), spreadOneByOne(x, 32, 2)) << std::hex << x;
  }
  EXPECT_EQ(spreadBitsBy3(0x1fffff), 0x1249249249249249ull);
  EXPECT_EQ(spreadBitsBy2(0xffffffff), 0x5555555555555555ull);
}
