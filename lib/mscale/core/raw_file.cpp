#include "mscale/core/raw_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "mscale/core/error.h"

namespace mscale {

RawFile::RawFile(const std::string& path, int flags) : path_(path) {
  fd_ = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
}

RawFile::~RawFile() {
  if (fd_ >= 0) ::close(fd_);
}

void RawFile::pwriteAll(const void* p, size_t n, uint64_t off) {
  const char* c = static_cast<const char*>(p);
  while (n) {
    const ssize_t w = ::pwrite(fd_, c, n, off_t(off));
    if (w <= 0) throw IoError(path_, std::string("write failed: ") + std::strerror(errno));
    c += w, n -= size_t(w), off += uint64_t(w);
  }
}

void RawFile::preadAll(void* p, size_t n, uint64_t off) const {
  char* c = static_cast<char*>(p);
  while (n) {
    const ssize_t r = ::pread(fd_, c, n, off_t(off));
    if (r <= 0) throw IoError(path_, "read failed (work file truncated?)");
    c += r, n -= size_t(r), off += uint64_t(r);
  }
}

void RawFile::truncate(uint64_t size) {
  if (::ftruncate(fd_, off_t(size)) != 0) throw IoError(path_, std::string("cannot size: ") + std::strerror(errno));
}

}  // namespace mscale
