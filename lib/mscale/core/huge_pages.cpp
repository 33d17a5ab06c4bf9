#include "mscale/core/huge_pages.h"

#include <cstdint>

#include <sys/mman.h>

namespace mscale::detail {

namespace {
constexpr size_t kHuge = size_t(2) << 20;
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
