// The seam of the engine's pass 3: what is done to one tile (load, compute, commit) apart
// from the scheduler that decides which tiles run, in which order and how many at once. A
// distributed run replaces the scheduler and keeps the steps. Internal to the engine.
#pragma once
#include <tbb/task_group.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/core/run_context.h"

namespace mscale::engine {

/// Runs `f` to its end even while the run is being cancelled. A signal or another tile's error
/// cancels the pipeline, and TBB then ends every parallel loop nested in the steps early,
/// without an exception. Nothing may then read what a half-run loop left where that is unsafe: a
/// radix sort's counts (its scatter went out of bounds: ASan, Engine.AFailedTile...), a tree
/// the ranges query, a commit that journals its tile. Those parts run here; the tile is
/// dropped afterwards, since the run was cancelled. An exception of `f` still propagates.
template <class F>
void runToItsEnd(F&& f) {
  tbb::task_group_context own(tbb::task_group_context::isolated);
  tbb::task_group group(own);
  group.run_and_wait(std::forward<F>(f));
}

/// One tile between its load and its commit.
struct TileWork {
  size_t tile = 0;
  PointSet points;  // the owned points [0, owned) first, then the halo; ids are input indices
  size_t owned = 0;
  std::vector<unsigned char> records;  // the owned points' records once computed, in `points` order
};

/// What pass 3 does to a tile. A tile's records are a function of its points only, so no
/// schedule of these steps can change an output bit; a tile is finished once committed.
class TileSteps {
 public:
  virtual ~TileSteps() = default;
  /// Reads the tile's points from the spill file of pass 2. One call at a time.
  virtual void load(size_t tile, TileWork& work) const = 0;
  /// Runs the stage over the tile's owned points. Concurrent calls on different tiles.
  virtual void compute(TileWork& work) const = 0;
  /// Writes the records into results.bin at their points' ids, then journals the tile: a
  /// --resume skips it from then on. One call at a time.
  virtual void commit(const TileWork& work) = 0;
};

/// Runs tiles through the steps. Memory is the scheduler's to bound: the tile size was chosen
/// for `tilesInFlight` tiles alive at once.
class TileScheduler {
 public:
  virtual ~TileScheduler() = default;
  /// Loads, computes and commits each of `tiles` (the tiles the journal lacks, by index).
  /// On an interrupt request it stops starting tiles and returns; an error of a step
  /// propagates. A tile is committed whole or not at all: a commit once begun runs to its
  /// end, and a tile computed while the run was being cancelled is not committed. Tiles not
  /// committed are computed again by --resume.
  virtual void run(const std::vector<size_t>& tiles, TileSteps& steps) = 0;
};

/// The scheduler of one process: a TBB pipeline of serial load, parallel compute and serial
/// commit in tile order, with at most `tilesInFlight` tiles alive at once.
class PipelineScheduler final : public TileScheduler {
 public:
  /// Stops starting tiles once `interrupter` is requested; it must outlive the scheduler.
  PipelineScheduler(uint64_t tilesInFlight, const Interrupter& interrupter)
      : tilesInFlight_(tilesInFlight), interrupter_(interrupter) {}
  void run(const std::vector<size_t>& tiles, TileSteps& steps) override;

 private:
  uint64_t tilesInFlight_;
  const Interrupter& interrupter_;
};

}  // namespace mscale::engine
