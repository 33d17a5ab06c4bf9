// Ranks: the processes of one distributed run, as the engine needs them (issue 17). The engine
// never includes MPI; the CLI hands it an implementation over MPI (tools/mpi_ranks).
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace mscale::engine {

/// This process's place among the processes of one run, and the three collectives the engine
/// uses. Every rank calls each collective in the same order (the engine's passes are the same
/// on every rank), always from the thread that called the Job.
class Ranks {
 public:
  virtual ~Ranks() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Rank 0's `bytes` to every rank.
  virtual void broadcast(std::string& bytes) const = 0;
  /// Every rank's bytes, in rank order, to every rank.
  virtual std::vector<std::string> allGather(const std::string& mine) const = 0;
  /// The largest of the ranks' values, to every rank: a barrier too.
  virtual int maxOver(int value) const = 0;
  bool root() const { return rank() == 0; }
};

/// Runs `step` on this rank, then agrees with every rank on how the step ended. When a rank
/// failed, every rank stops here: rank 0 rethrows its own error, or throws StoppedByPeer with
/// the message of the lowest rank that failed ("rank 2: ..."); the other ranks throw a silent
/// StoppedByPeer. Every rank's exit code is the largest of the failed ranks' codes. So none waits in
/// a collective for one that is gone, and a failure is said once, by rank 0.
void agreeOn(const Ranks& ranks, const std::function<void()>& step);

}  // namespace mscale::engine
