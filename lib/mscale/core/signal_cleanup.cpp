#include "mscale/core/signal_cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

namespace mscale {
namespace {

// A fixed table, no allocation: the handler may run while another thread is inside malloc.
constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, else kFile, kFolder or kLock
  char path[kPathMax];
};
Slot g_slots[kSlots];
constexpr int kFile = 2, kFolder = 3, kLock = 4;

/// The entries of a folder the run made (flat: salient writes no subfolders), then the folder.
void removeFolder(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) char buf[4096];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        // struct linux_dirent64: ino (8), off (8), reclen (2), type (1), name.
        unsigned short reclen;
        std::memcpy(&reclen, buf + off + 16, sizeof reclen);
        const char* name = buf + off + 19;
        if (std::strcmp(name, ".") != 0 && std::strcmp(name, "..") != 0) ::unlinkat(fd, name, 0);
        off += reclen;
      }
    }
    ::close(fd);
  }
  ::rmdir(path);
}

void onSignal(int sig) {
  const int saved = errno;
  // Outputs first, locks after (see TempKind).
  for (auto& s : g_slots) {
    const int st = s.state.load(std::memory_order_acquire);
    if (st == kFile) ::unlink(s.path);
    else if (st == kFolder) removeFolder(s.path);
  }
  for (auto& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == kLock) ::unlink(s.path);
  errno = saved;
  // SA_RESETHAND restored the default action and SA_NODEFER leaves the signal unblocked: it
  // ends the process now, with the status of the signal.
  ::raise(sig);
}

}  // namespace

int registerTempPath(const std::string& path, TempKind kind) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].state.store(kind == TempKind::Folder ? kFolder : kind == TempKind::Lock ? kLock : kFile,
                           std::memory_order_release);
    return i;
  }
  return -1;
}

void unregisterTempPath(int handle) {
  if (handle >= 0 && handle < kSlots) g_slots[handle].state.store(0, std::memory_order_release);
}

void removeTempPathsOnSignals() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_NODEFER;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // nohup stays nohup
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace mscale
