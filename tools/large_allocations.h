// How the mscale process allocates its large buffers.
#pragma once

namespace mscale::cli {

/// Keeps glibc from unmapping and mapping each large buffer again: a freed buffer is reused
/// by the next, without new page faults. For the subcommands that allocate and free buffers of
/// ~100 MB in turn: curvature and salient (per radius and axis: faults were 15% of igea's time at
/// r = 0.03) and normals (load, tree, records: 12,000 faults -> 5,000 on 1M points, 1.3 ->
/// 1.2 s). Not for analyze: its peak memory grew from 590 to 710 MB for no time.
void keepLargeAllocations();

/// Runs this program again, once, with glibc's tunable glibc.malloc.hugetlb=1 added to
/// GLIBC_TUNABLES, so that malloc asks for transparent huge pages (Debian's THP mode is
/// "madvise": without the tunable nothing asks, and every 4 kB of a fresh buffer is a page
/// fault). Tunables are read only when a process starts, hence the exec.
///
/// Returns (and the program runs as it is) when GLIBC_TUNABLES already names the tunable (a
/// user's own value wins), when MSCALE_HUGE_PAGES=0, when the kernel's THP mode is not
/// "madvise" (with "always" every large mapping gets huge pages anyway; with "never" none
/// does), under AddressSanitizer (its allocator ignores glibc's tunables) or valgrind (the new
/// image would run unchecked), or when the exec fails. The restarted process puts
/// GLIBC_TUNABLES back as it was, so that the programs it starts do not inherit the tunable.
/// Call it first, before any thread, file or MPI state exists: the exec keeps the process id,
/// the arguments and the open files.
void reexecWithHugePageMalloc(char** argv);

}  // namespace mscale::cli
