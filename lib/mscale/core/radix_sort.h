// A stable sort by an unsigned 64-bit key, in parallel: least-significant-digit radix sort.
//
// Why not tbb::parallel_sort: a tile's Morton order is a million comparisons deep, and a radix
// pass over the array is a few milliseconds. A stable sort also gives the one order that a sort
// by (key, position) would, so a caller whose entries were made in position order needs no
// tie-breaker in the key. The price is a second array as large as the input: not for sorts
// whose input is a large share of the run's memory.
//
// Determinism: the array is cut into blocks of a fixed size (not by thread count), each
// block's counts are taken, and entries go to (digit, block, position in block): the result
// is the stable order whatever the threads.
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include "mscale/core/huge_pages.h"

namespace mscale {

/// Sorts `v` by `key(entry)` (uint64_t), keeping the order of entries with equal keys.
/// Byte digits; a digit that is the same in every key (the unused top bits of a Morton code,
/// say) costs no pass.
template <class T, class Key>
void stableRadixSort(std::vector<T>& v, Key key) {
  constexpr size_t kBlock = size_t(1) << 16, kDigits = 8, kBuckets = 256;
  const size_t n = v.size(), blocks = (n + kBlock - 1) / kBlock;
  if (n < 2) return;
  using Counts = std::array<uint32_t, kBuckets>;
  // The passes run whole even when the caller's work is being cancelled (a signal, another
  // tile's error): TBB would end them early without an exception, and a scatter through
  // counts cut short writes out of bounds.
  tbb::task_group_context whole(tbb::task_group_context::isolated);
  // Every digit's counts per block, from one read of the keys.
  std::vector<std::array<Counts, kDigits>> count(blocks);
  tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
    auto& c = count[b];
    for (auto& d : c) d.fill(0);
    for (size_t i = b * kBlock, end = std::min(n, i + kBlock); i < end; ++i) {
      const uint64_t k = key(v[i]);
      for (size_t d = 0; d < kDigits; ++d) ++c[d][(k >> (8 * d)) & 0xff];
    }
  }, whole);
  std::vector<T> other;
  resizeInParallel(other, n);
  std::vector<T>* from = &v;
  std::vector<T>* to = &other;
  std::vector<std::array<size_t, kBuckets>> start(blocks);
  bool moved = false;
  for (size_t d = 0; d < kDigits; ++d) {
    // The pass is skipped when one bucket holds every key: the order would not change.
    size_t first = 0;
    while (first < kBuckets && count[0][d][first] == 0) ++first;
    uint64_t inFirst = 0;
    for (size_t b = 0; b < blocks; ++b) inFirst += count[b][d][first];
    if (inFirst == n) continue;
    // After a pass the blocks hold other entries (the totals stay): count them again.
    if (moved) {
      tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
        auto& c = count[b][d];
        c.fill(0);
        for (size_t i = b * kBlock, end = std::min(n, i + kBlock); i < end; ++i) ++c[(key((*from)[i]) >> (8 * d)) & 0xff];
      }, whole);
    }
    size_t at = 0;
    for (size_t bucket = 0; bucket < kBuckets; ++bucket)
      for (size_t b = 0; b < blocks; ++b) start[b][bucket] = at, at += count[b][d][bucket];
    tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
      auto& s = start[b];
      for (size_t i = b * kBlock, end = std::min(n, i + kBlock); i < end; ++i) {
        const T& e = (*from)[i];
        (*to)[s[(key(e) >> (8 * d)) & 0xff]++] = e;
      }
    }, whole);
    std::swap(from, to);
    moved = true;
  }
  if (from != &v) v.swap(*from);
}

}  // namespace mscale
