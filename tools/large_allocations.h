// How the mscale process allocates its large buffers.
#pragma once

namespace mscale::cli {

/// Keeps glibc from unmapping and mapping each large buffer again (page faults were 15% of the
/// time on igea at r = 0.03). For the subcommands whose column solids allocate and free ~100 MB
/// buffers per radius and axis (curvature, salient).
void keepLargeAllocations();

/// Runs this program again, once, with glibc's tunable glibc.malloc.hugetlb=1 added to
/// GLIBC_TUNABLES, so that malloc asks for transparent huge pages (Debian's THP mode is
/// "madvise": without the tunable nothing asks, and every 4 kB of a fresh buffer is a page
/// fault). Tunables are read only when a process starts, hence the exec.
///
/// Returns (and the program runs as it is) when GLIBC_TUNABLES already names the tunable (a
/// user's own value wins), when MSCALE_HUGE_PAGES=0, under AddressSanitizer (its allocator
/// ignores glibc's tunables), or when the exec fails. Call it first, before any thread, file
/// or MPI state exists: the exec keeps the process id, the arguments and the open files.
void reexecWithHugePageMalloc(char** argv);

}  // namespace mscale::cli
