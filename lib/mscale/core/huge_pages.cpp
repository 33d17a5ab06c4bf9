#include "mscale/core/huge_pages.h"

#include <algorithm>
#include <cstdint>

#include <sys/mman.h>

#include <tbb/parallel_for.h>

namespace mscale::detail {

namespace {
size_t roundUp(size_t bytes) { return (bytes + kHuge - 1) / kHuge * kHuge; }
}  // namespace

/// Maps 2 MB more than needed and trims both ends, so that the mapping starts on a huge-page
/// boundary (the kernel backs only aligned 2 MB ranges with huge pages).
void* mapHugePages(size_t bytes) {
  const size_t len = roundUp(bytes);
  void* raw = mmap(nullptr, len + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const uintptr_t begin = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = (begin + kHuge - 1) / kHuge * kHuge;
  if (aligned > begin) munmap(raw, aligned - begin);
  const uintptr_t end = begin + len + kHuge;
  if (end > aligned + len) munmap(reinterpret_cast<void*>(aligned + len), end - (aligned + len));
  madvise(reinterpret_cast<void*>(aligned), len, MADV_HUGEPAGE);  // advice: failure only costs speed
  return reinterpret_cast<void*>(aligned);
}

void unmapHugePages(void* p, size_t bytes) { munmap(p, roundUp(bytes)); }

}  // namespace mscale::detail

namespace mscale {

void prefaultInParallel(void* p, size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  constexpr uintptr_t kPage = 4096;
  // Whole pages inside the range only: the partial pages at its ends may hold other live data
  // (populating does not change contents, but there is nothing to gain there).
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kPage - 1) / kPage * kPage;
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) / kPage * kPage;
  if (end <= begin || end - begin < detail::kHugePageThreshold) return;
  // Pieces on huge-page boundaries, so that no two threads fault the same huge page.
  const uintptr_t first = begin / detail::kHuge * detail::kHuge;
  const size_t pieces = (end - first + detail::kHuge - 1) / detail::kHuge;
  tbb::parallel_for(size_t(0), pieces, [&](size_t i) {
    const uintptr_t a = std::max(begin, first + i * detail::kHuge), b = std::min(end, first + (i + 1) * detail::kHuge);
    madvise(reinterpret_cast<void*>(a), b - a, MADV_POPULATE_WRITE);  // advice: failure only costs speed
  });
#else
  (void)p, (void)bytes;
#endif
}

}  // namespace mscale
