// Morton (Z-order) codes by bit spreading: the engine's tile order (three axes) and the order
// in which curvature evaluates its balls (two).
#pragma once
#include <cstdint>

namespace mscale {

/// The 21 low bits of x moved to bits 0, 3, 6, ..., 60.
inline uint64_t spreadBitsBy3(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

/// The 32 low bits of x moved to the even bits.
inline uint64_t spreadBitsBy2(uint64_t x) {
  x &= 0xffffffffull;
  x = (x | x << 16) & 0x0000ffff0000ffffull;
  x = (x | x << 8) & 0x00ff00ff00ff00ffull;
  x = (x | x << 4) & 0x0f0f0f0f0f0f0f0full;
  x = (x | x << 2) & 0x3333333333333333ull;
  x = (x | x << 1) & 0x5555555555555555ull;
  return x;
}

}  // namespace mscale
