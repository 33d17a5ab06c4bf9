#include "large_allocations.h"

#include <malloc.h>

namespace mscale::cli {

void keepLargeAllocations() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace mscale::cli
