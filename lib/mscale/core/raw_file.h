// A file opened for positional reads and writes, for the engine's work files and the shards
// of a distributed run's output: every failure is an IoError naming the file.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace mscale {

class RawFile {
 public:
  /// `flags` as for open(2) (O_RDONLY, O_RDWR | O_CREAT, ...); created files get mode 0644.
  RawFile(const std::string& path, int flags);
  ~RawFile();
  RawFile(const RawFile&) = delete;
  RawFile& operator=(const RawFile&) = delete;
  void pwriteAll(const void* p, size_t n, uint64_t off);
  /// Short files are an error ("truncated?"): a work file is never read beyond what was written.
  void preadAll(void* p, size_t n, uint64_t off) const;
  void truncate(uint64_t size);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace mscale
