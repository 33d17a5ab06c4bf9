// stableRadixSort (core/radix_sort.h) against std::stable_sort: the same order of (key,
// position) entries, on 1, 2 and 3 threads, with ties, keys that use few bits and sizes around
// the block size.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include <tbb/global_control.h>

#include "mscale/core/radix_sort.h"

using namespace mscale;

namespace {
using Entry = std::pair<uint64_t, uint32_t>;  // key, position made
uint64_t keyOf(const Entry& e) { return e.first; }

std::vector<Entry> entries(size_t n, uint64_t mask, uint64_t offset, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<Entry> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = {(rng() & mask) + offset, uint32_t(i)};
  return v;
}
}  // namespace

TEST(StableRadixSort, GivesStableSortsOrderWhateverTheThreads) {
  struct Case {
    size_t n;
    uint64_t mask, offset;  // key = (random & mask) + offset
  };
  const Case cases[] = {
      {0, ~0ull, 0},
      {1, ~0ull, 0},
      {1000, ~0ull, 0},                  // every digit in use
      {65536, 0xff, 0},                  // exactly one block; one digit, many ties
      {65537, 0xffff00000000ull, 7},     // a block and one; a constant low byte and top bytes
      {200003, 0x3fffull << 40, 1ull << 63},  // the orientation's shape: top bits, zero middle
      {150000, 0, 42},                   // one key: no pass at all
  };
  for (const auto& c : cases) {
    const auto input = entries(c.n, c.mask, c.offset, unsigned(c.n));
    auto expected = input;
    std::stable_sort(expected.begin(), expected.end(), [](const Entry& a, const Entry& b) { return a.first < b.first; });
    for (int threads : {1, 2, 3}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
      auto v = input;
      stableRadixSort(v, keyOf);
      ASSERT_EQ(v, expected) << c.n << " entries, mask " << std::hex << c.mask << ", " << std::dec << threads
                             << " threads";
    }
  }
}
