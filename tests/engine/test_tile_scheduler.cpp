// The pipeline scheduler under cancellation: a signal or an error in one tile cancels the
// pipeline, and TBB then ends the parallel loops nested in the other tiles' steps early,
// without an exception. A tile is committed whole or not at all (a --resume recomputes it).
#include <gtest/gtest.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "mscale/core/error.h"
#include "mscale/engine/tile_scheduler.h"

using namespace mscale;

namespace {
/// Waits (at most 5 s, so that a broken schedule fails instead of hanging) until `flag`.
void waitFor(const std::atomic<bool>& flag) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!flag && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::microseconds(100));
}

constexpr int kParts = 64;  // a step's nested loop: 64 parts of 1 ms

/// Counts the parts of a nested parallel loop that ran.
int nestedLoop(std::atomic<bool>* started = nullptr) {
  std::atomic<int> ran{0};
  tbb::parallel_for(0, kParts, 1, [&](int) {
    if (started) *started = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ++ran;
  });
  return ran;
}

/// Tile 0 commits through a nested loop; tile 1's compute fails (or requests the interrupt
/// and polls it, as the engine's ranges do) once that commit is under way.
struct FailDuringACommit final : engine::TileSteps {
  bool interrupt = false;
  Interrupter* interrupter = nullptr;
  mutable std::atomic<bool> committing{false};
  std::atomic<int> committedParts{-1};
  void load(size_t tile, engine::TileWork& w) const override { w.tile = tile; }
  void compute(engine::TileWork& w) const override {
    if (w.tile != 1) return;
    waitFor(committing);
    if (!interrupt) throw NumericalError("a failing tile");
    interrupter->request(2);
    interrupter->check();
  }
  void commit(const engine::TileWork& w) override {
    if (w.tile == 0) committedParts = nestedLoop(&committing);
  }
};

/// Tile 0 computes through a nested loop; tile 1's compute fails while it runs.
struct FailDuringACompute final : engine::TileSteps {
  mutable std::atomic<bool> computing{false};
  mutable std::atomic<int> computedParts{-1};
  std::atomic<int> committedWith{-2};  // tile 0's parts when it was committed; -2: never
  void load(size_t tile, engine::TileWork& w) const override { w.tile = tile; }
  void compute(engine::TileWork& w) const override {
    if (w.tile == 0) computedParts = nestedLoop(&computing);
    if (w.tile != 1) return;
    waitFor(computing);
    throw NumericalError("a failing tile");
  }
  void commit(const engine::TileWork& w) override {
    if (w.tile == 0) committedWith = computedParts.load();
  }
};
}  // namespace

TEST(TileScheduler, ACommitUnderWayWhenAnotherTileFailsRunsToItsEnd) {
  for (const bool interrupt : {false, true}) {
    Interrupter interrupter;
    FailDuringACommit steps;
    steps.interrupt = interrupt, steps.interrupter = &interrupter;
    tbb::task_arena(2).execute([&] {
      engine::PipelineScheduler scheduler(3, interrupter);
      EXPECT_ANY_THROW(scheduler.run({0, 1, 2, 3}, steps));
    });
    // Cut short, tile 0's records would be journaled in the wrong rows.
    EXPECT_EQ(steps.committedParts, kParts) << (interrupt ? "interrupt" : "error");
  }
}

// A guard: TBB itself runs no later filter of a cancelled pipeline (the scheduler's own check
// covers only a commit begun in the instant of the cancellation), so this holds without it.
TEST(TileScheduler, ATileComputedWhileTheRunFailsIsNotCommitted) {
  FailDuringACompute steps;
  Interrupter interrupter;
  tbb::task_arena(2).execute([&] {
    engine::PipelineScheduler scheduler(3, interrupter);
    EXPECT_THROW(scheduler.run({0, 1, 2, 3}, steps), NumericalError);
  });
  // Tile 0's loop was cancelled part-way (or ran whole): committed only if whole.
  EXPECT_TRUE(steps.committedWith == -2 || steps.committedWith == kParts) << steps.committedWith;
}
