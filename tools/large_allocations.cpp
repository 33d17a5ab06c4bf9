#include "large_allocations.h"

#include <malloc.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#define MSCALE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang before 2025 defines no __SANITIZE_ADDRESS__
#define MSCALE_ASAN 1
#endif
#endif

namespace mscale::cli {

void keepLargeAllocations() {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

namespace {

/// Where the restarted process finds the GLIBC_TUNABLES its parent had ("" for none; unset in
/// a process that was not restarted).
constexpr const char* kSavedTunables = "MSCALE_SAVED_GLIBC_TUNABLES";

/// The tunable changes something only where malloc's advice is what the kernel follows.
bool hugePagesOnAdvice() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(f, mode);
  return mode.find("[madvise]") != std::string::npos;
}

}  // namespace

// On the 2-core VM of docs/performance.md a 4 kB page fault costs about 7 us: `mscale normals`
// of 1M points took 56,600 faults and 1.63 s, with the tunable 12,000 faults and 1.3 s. The
// exec costs one more start of the program (25 ms, mostly the dynamic loader).
void reexecWithHugePageMalloc(char** argv) {
#if defined(MSCALE_ASAN)
  (void)argv;
#else
  if (const char* saved = std::getenv(kSavedTunables)) {
    // The restarted process: ld.so has read the tunable; its children get the parent's value.
    if (*saved) setenv("GLIBC_TUNABLES", saved, 1);
    else unsetenv("GLIBC_TUNABLES");
    unsetenv(kSavedTunables);
    // Run through /proc/self/exe, the process is named "exe": top, ps -C and pkill should see
    // the program's own name.
    const std::string name = std::filesystem::path(argv[0]).filename().string();
    if (!name.empty()) prctl(PR_SET_NAME, name.c_str());
    return;
  }
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  if (const char* off = std::getenv("MSCALE_HUGE_PAGES"); off && std::strcmp(off, "0") == 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, kTunable)) return;
  // Under valgrind the exec would run the program natively, unchecked.
  if (const char* preload = std::getenv("LD_PRELOAD"); preload && std::strstr(preload, "vgpreload")) return;
  if (!hugePagesOnAdvice()) return;
  const std::string before = tunables ? tunables : "";
  const std::string value = (before.empty() ? std::string() : before + ":") + kTunable + "=1";
  if (setenv(kSavedTunables, before.c_str(), 1) != 0 || setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  // /proc/self/exe is the running file even when its path has since been replaced or removed.
  execv("/proc/self/exe", argv);
  // The exec failed (no /proc): carry on with the default allocator, the environment as it was.
  unsetenv(kSavedTunables);
  if (tunables) setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
#endif
}

}  // namespace mscale::cli
