// BitRound: float32 values rounded to their B leading mantissa bits, so that the discarded
// bits are zeros and a store's shuffle + deflate compresses them away (Klöwer et al. 2021,
// "Compressing atmospheric data into its real information content"; netCDF-C 4.9's
// NC_QUANTIZE_BITROUND, whose attribute name the stores use). The values stay float32: any
// reader decodes them without a filter.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace mscale {

/// The attribute a quantized dataset carries, with B as its value (netCDF-C's name, which
/// xarray and the netCDF tools report).
constexpr const char* kBitRoundAttribute = "_QuantizeBitRoundNumberOfSignificantBits";

/// v rounded to nearest, ties to even, at `keepBits` explicit mantissa bits (1..23; 23 and 0
/// leave v as it is). |result - v| <= 2^-(keepBits + 1) |v| for every normal v. NaN and
/// infinities stay as they are; a finite value that would round past FLT_MAX is truncated
/// instead, so no finite value becomes infinite.
inline float bitRound(float v, int keepBits) {
  if (keepBits <= 0 || keepBits >= 23) return v;
  uint32_t u;
  std::memcpy(&u, &v, sizeof u);
  if ((u & 0x7f800000u) == 0x7f800000u) return v;  // NaN or infinity
  const int drop = 23 - keepBits;
  const uint32_t mask = ~((uint32_t(1) << drop) - 1);
  // Adding half an ulp of the kept bits, less one unless the last kept bit is odd, then
  // truncating, rounds to nearest with ties to even; a carry into the exponent is correct.
  const uint32_t rounded = (u + ((uint32_t(1) << (drop - 1)) - 1) + ((u >> drop) & 1)) & mask;
  if ((rounded & 0x7f800000u) == 0x7f800000u) u &= mask;
  else u = rounded;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

}  // namespace mscale
