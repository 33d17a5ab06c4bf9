#include "large_allocations.h"

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace mscale::cli {

void keepLargeAllocations() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

// On the 2-core VM of docs/performance.md a 4 kB page fault costs about 7 us: `mscale normals`
// of 1M points took 56,600 faults and 1.63 s, with the tunable 10,600 faults and 1.29 s. The
// exec costs one more start of the program (70 ms, mostly the dynamic loader).
void reexecWithHugePageMalloc(char** argv) {
#if defined(__SANITIZE_ADDRESS__)
  (void)argv;
#else
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  if (const char* off = std::getenv("MSCALE_HUGE_PAGES"); off && std::strcmp(off, "0") == 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, kTunable)) return;
  const std::string value =
      (tunables && *tunables ? std::string(tunables) + ":" : std::string()) + kTunable + "=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The exec failed (no /proc): carry on with the default allocator, and do not hand the
  // tunable to child processes as if it were in effect here.
  if (tunables) setenv("GLIBC_TUNABLES", tunables, 1);
  else unsetenv("GLIBC_TUNABLES");
#endif
}

}  // namespace mscale::cli
