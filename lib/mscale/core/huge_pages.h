// HugeVector: a std::vector whose large arrays are mapped with transparent huge pages
// (madvise(MADV_HUGEPAGE); Debian's default THP mode is "madvise"), so that first touch of a
// 100 MB array costs 50 page faults instead of 25,000.
#pragma once
#include <cstddef>
#include <memory>
#include <new>
#include <vector>

namespace mscale {

namespace detail {
void* mapHugePages(size_t bytes);  // nullptr on failure
void unmapHugePages(void* p, size_t bytes);
constexpr size_t kHugePageThreshold = size_t(4) << 20;  // smaller arrays come from malloc
constexpr size_t kHuge = size_t(2) << 20;
}  // namespace detail

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(size_t n) {
    if (n * sizeof(T) < detail::kHugePageThreshold) return std::allocator<T>().allocate(n);
    if (void* p = detail::mapHugePages(n * sizeof(T))) return static_cast<T*>(p);
    throw std::bad_alloc();
  }
  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < detail::kHugePageThreshold) return std::allocator<T>().deallocate(p, n);
    detail::unmapHugePages(p, n * sizeof(T));
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

/// Faults in the pages of [p, p + bytes) on every thread, 2 MB at a time
/// (madvise(MADV_POPULATE_WRITE), Linux 5.14), so that the kernel clears fresh pages in
/// parallel. Only speed depends on it: where the kernel refuses, nothing happens.
void prefaultInParallel(void* p, size_t bytes);

/// v.resize(n) for a one-off growth (it reserves exactly n), the new elements' pages faulted in
/// on every thread first. A vector zeroes what it grows by on one thread; on the VMs of
/// docs/performance.md a fresh page's fault costs more than that zeroing, and a tile's arrays
/// are a hundred megabytes of fresh pages.
template <class Vector>
void resizeInParallel(Vector& v, size_t n) {
  if (n > v.size()) {
    v.reserve(n);
    prefaultInParallel(v.data() + v.size(), (n - v.size()) * sizeof(*v.data()));
  }
  v.resize(n);
}

}  // namespace mscale
