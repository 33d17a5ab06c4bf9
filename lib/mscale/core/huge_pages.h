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

}  // namespace mscale
