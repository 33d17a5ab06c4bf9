// WorkDir: the scratch folder of one engine run: manifest, spilled tiles, results, journal.
#pragma once
#include <cstdint>
#include <set>
#include <string>

#include "mscale/core/run_context.h"

namespace mscale::engine {

/// "<output>.work/" by default. The manifest names what the run computes (input identity,
/// stage signature, tiling); a resumed run must match it exactly. The journal lists finished
/// tiles, one per line, each appended after the tile's results are written. In a distributed
/// run each rank appends to its own journal ("journal", "journal.1", ...): one file is never
/// appended by two processes, and a resume reads them all, with any number of ranks.
class WorkDir {
 public:
  explicit WorkDir(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

  /// Starts afresh (removing an old folder) or, with resume, checks the manifest and keeps
  /// the journal. Returns the set of tiles already finished. Says which it did to `context`'s
  /// logger.
  std::set<uint64_t> open(const std::string& manifest, bool resume, const RunContext& context);
  /// Rank `rank` (> 0) of a distributed run opens its journal in the folder rank 0 opened.
  void join(int rank);
  void markDone(uint64_t tile);
  void closeJournal();
  void remove();

 private:
  std::string path_;
  int journalFd_ = -1;
};

/// "size:mtime" of a file, for manifests.
std::string fileIdentity(const std::string& path);

}  // namespace mscale::engine
