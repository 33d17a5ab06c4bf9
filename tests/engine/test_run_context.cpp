// The engine under run contexts: an interrupt of one context leaves a concurrent run under
// another untouched; the context's thread count bounds the run and changes no bit; the engine
// prints nothing by itself and tells the context's logger that it resumed.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <functional>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mscale/core/error.h"
#include "mscale/engine/engine.h"
#include "mscale/io/scan_writer.h"
#include "support/test_support.h"

using namespace mscale;

namespace {

/// For each point, the count and the id sum of its neighbours within r; `onRange` (optional) is
/// called at the start of every range, and the widest arena a range ran in is noted.
class CountingStage final : public engine::TileStage {
 public:
  explicit CountingStage(double r, std::function<void()> onRange = {}) : r_(r), onRange_(std::move(onRange)) {}
  std::string name() const override { return "count"; }
  engine::StageNeeds needs() const override { return {engine::StageNeeds::Kind::Neighbourhood, r_}; }
  size_t recordBytes() const override { return 16; }
  std::string signature() const override { return "r=" + std::to_string(r_); }
  void computeRange(const engine::TileView& t, const engine::TileRecords& out) const override {
    if (onRange_) onRange_();
    const int c = tbb::this_task_arena::max_concurrency();
    for (int w = widest_.load(); c > w && !widest_.compare_exchange_weak(w, c);) {
    }
    std::vector<spatial::Neighbor> nb;
    for (size_t i = out.begin(); i < out.end(); ++i) {
      t.tree.radius(t.points.position(i), r_, nb);
      uint64_t rec[2] = {nb.size(), 0};
      for (const auto& n : nb) rec[1] += t.points.ids[n.index];
      std::memcpy(out[i], rec, 16);
    }
  }
  int widest() const { return widest_.load(); }

 private:
  double r_;
  std::function<void()> onRange_;
  mutable std::atomic<int> widest_{0};
};

PointSet cloud(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  PointSet p;
  for (int i = 0; i < n; ++i) p.positions.insert(p.positions.end(), {u(rng), u(rng), 0.2 * u(rng)});
  return p;
}

/// The records of a run over points in memory, in input order.
std::vector<unsigned char> records(const RunContext& context, const PointSet& points, const std::string& work,
                                   const CountingStage& stage, uint64_t tilePoints = 2000) {
  engine::EngineOptions o;
  o.tilePoints = tilePoints;
  o.workDir = work;
  engine::Job job(context, points, "the points", o);
  job.scan();
  job.run(stage);
  std::vector<unsigned char> all;
  job.forEachChunk(4096, [&](const PointSet& p, const unsigned char* rec) { all.insert(all.end(), rec, rec + 16 * p.size()); });
  job.finish();
  return all;
}

}  // namespace

TEST(RunContext, InterruptingOneContextLeavesAConcurrentRunUnderAnotherUntouched) {
  const auto dir = test::tempDir("context");
  const PointSet pa = cloud(20000, 1), pb = cloud(20000, 2);
  const auto reference = records(RunContext(1), pb, dir + "/ref", CountingStage(0.03));

  Interrupter stopA;
  const RunContext a(1, stopA), b(1);
  // A is interrupted while B is in flight: B's first range waits for it, and B's later ranges
  // then poll B's interrupter, which a process-wide flag would have raised too. (The waits end
  // after a minute, so that a broken run fails instead of hanging.)
  std::atomic<bool> bStarted{false};
  auto waitFor = [](const std::function<bool()>& done) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!done() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  };
  const CountingStage stageB(0.03, [&] {
    if (bStarted.exchange(true)) return;
    waitFor([&] { return stopA.requested(); });
  });
  const CountingStage stageA(0.03, [&] {
    waitFor([&] { return bStarted.load(); });
    stopA.request(SIGINT);
  });
  int exitA = 0;
  std::vector<unsigned char> gotB;
  std::string errorB;
  std::thread ta([&] {
    try {
      records(a, pa, dir + "/a", stageA);
    } catch (const Interrupted& e) {
      exitA = e.exitCode();
    }
  });
  std::thread tb([&] {
    try {
      gotB = records(b, pb, dir + "/b", stageB);
    } catch (const std::exception& e) {
      errorB = e.what();
    }
  });
  ta.join();
  tb.join();
  EXPECT_EQ(exitA, 128 + SIGINT);
  EXPECT_TRUE(stopA.requested());
  EXPECT_EQ(errorB, "");
  EXPECT_FALSE(b.interruptRequested());
  EXPECT_TRUE(gotB == reference) << "the run under the other context must finish with its bits";
}

TEST(RunContext, OneThreadRunsInAnArenaOfOneAndGivesTheBitsOfTwo) {
  const auto dir = test::tempDir("context");
  const PointSet p = cloud(30000, 3);
  const CountingStage one(0.03), two(0.03);
  const auto r1 = records(RunContext(1), p, dir + "/1", one, 3000);
  const auto r2 = records(RunContext(2), p, dir + "/2", two, 3000);
  EXPECT_EQ(one.widest(), 1);
  EXPECT_EQ(two.widest(), 2);
  ASSERT_EQ(r1.size(), 16u * p.size());
  EXPECT_TRUE(r1 == r2);
}

TEST(RunContext, TheEnginePrintsNothingByItselfAndTellsTheLoggerItResumed) {
  const auto dir = test::tempDir("context");
  io::writeScan(dir + "/c.ply", cloud(20000, 4));
  engine::EngineOptions o;
  o.tilePoints = 2000;
  o.workDir = dir + "/w";
  const CountingStage stage(0.03);
  uint64_t tiles = 0;
  {
    // Computed and not finished: the journal stays, as after a kill.
    const RunContext context(1);
    engine::Job job(context, dir + "/c.ply", o);
    job.scan();
    job.run(stage);
    tiles = job.stats().tiles;
    ASSERT_GT(tiles, 1u);
  }
  o.resume = true;
  {
    const RunContext silent(1);
    test::StderrCapture err;
    engine::Job job(silent, dir + "/c.ply", o);
    job.scan();
    job.run(stage);
    EXPECT_EQ(job.stats().tilesResumed, tiles);
    EXPECT_EQ(err.finish(), "");
  }
  std::vector<std::string> lines;
  RunContext logged(1);
  logged.setLogger([&](const std::string& m) { lines.push_back(m); });
  engine::Job job(logged, dir + "/c.ply", o);
  job.scan();
  job.run(stage);
  job.finish();
  EXPECT_EQ(lines, (std::vector<std::string>{"resuming: " + std::to_string(tiles) + " tiles already finished"}));
}
