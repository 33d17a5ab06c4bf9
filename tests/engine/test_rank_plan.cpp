// The plan of a distributed run: tiles to ranks (against a brute-force optimum), the tiles'
// estimates from the occupancy (against the exact counts of the spill), the agreement of ranks on a
// failure, and resumes that read every rank's journal.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>

#include "mscale/core/error.h"
#include "mscale/engine/rank_plan.h"
#include "mscale/engine/ranks.h"
#include "mscale/engine/tile_grid.h"
#include "mscale/engine/work_dir.h"
#include "support/test_support.h"

using namespace mscale;

namespace {

/// The smallest bottleneck of any split of `cost` into at most `ranks` contiguous runs, by
/// dynamic programming over prefixes: the oracle of assignTiles.
double bestBottleneck(const std::vector<double>& cost, int ranks) {
  const size_t n = cost.size();
  std::vector<std::vector<double>> best(size_t(ranks) + 1, std::vector<double>(n + 1, std::numeric_limits<double>::infinity()));
  best[0][0] = 0;
  for (int r = 1; r <= ranks; ++r)
    for (size_t end = 0; end <= n; ++end)
      for (size_t start = 0; start <= end; ++start) {
        double run = 0;
        for (size_t t = start; t < end; ++t) run += cost[t];
        best[size_t(r)][end] = std::min(best[size_t(r)][end], std::max(best[size_t(r) - 1][start], run));
      }
  return best[size_t(ranks)][n];
}

}  // namespace

TEST(RankPlan, ContiguousRunsWithTheSmallestBottleneck) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const size_t n = 1 + rng() % 12;
    const int ranks = 1 + int(rng() % 5);
    std::vector<double> cost(n);
    for (double& c : cost) c = u(rng) < 0.2 ? 0.0 : std::round(100 * u(rng));  // empty tiles too
    const std::vector<int> owner = engine::assignTiles(cost, ranks);
    ASSERT_EQ(owner.size(), n);
    std::vector<double> load(size_t(ranks), 0);
    for (size_t t = 0; t < n; ++t) {
      ASSERT_GE(owner[t], 0);
      ASSERT_LT(owner[t], ranks);
      if (t) {
        ASSERT_GE(owner[t], owner[t - 1]) << "runs are contiguous";
      }
      load[size_t(owner[t])] += cost[t];
    }
    EXPECT_NEAR(*std::max_element(load.begin(), load.end()), bestBottleneck(cost, ranks), 1e-9 * (1 + bestBottleneck(cost, ranks)))
        << "trial " << trial;
  }
}

TEST(RankPlan, EstimatesOwnExactlyAndMatchTheHalo) {
  // Points on a wavy sheet, as a scan is: the estimates against the counts of every point.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 3>> pts(20000);
  Bounds3 b;
  for (auto& p : pts) {
    p = {100 * u(rng), 60 * u(rng), 0};
    p[2] = 5 * std::sin(p[0] / 9) * std::cos(p[1] / 7) + 0.2 * u(rng);
    b.extend(p.data());
  }
  engine::OccupancyCounter occ(b);
  for (const auto& p : pts) occ.add(p.data());
  const double halo = 2.5;
  const int cells = occ.chooseTileCells(2000, int(std::ceil(halo / occ.cellSize())));
  const engine::TileGrid grid = engine::TileGrid::cover(b, occ.origin(), occ.cellSize() * cells);
  const auto est = occ.estimateTiles(grid, cells, halo);
  ASSERT_EQ(est.size(), grid.count());
  std::vector<uint64_t> owned(grid.count(), 0), haloOf(grid.count(), 0);
  std::vector<size_t> near;
  for (const auto& p : pts) {
    ++owned[grid.tileOf(p.data())];
    grid.haloTiles(p.data(), halo, near);
    for (size_t t : near) ++haloOf[t];
  }
  uint64_t haloExact = 0, haloEstimated = 0;
  for (size_t t = 0; t < grid.count(); ++t) {
    EXPECT_EQ(est[t].owned, owned[t]) << "tile " << t;
    haloExact += haloOf[t], haloEstimated += est[t].halo;
  }
  // Points are uniform in x and y here, as the estimate assumes within a cell: the halo of all
  // tiles together within 10% of the spill's (the box distance counts a little more at corners).
  EXPECT_NEAR(double(haloEstimated), double(haloExact), 0.10 * double(haloExact));
  // The plan over 3 ranks: the points each rank needs from the others, against the exact count
  // (each point once per rank that has a tile within reach of it).
  const std::vector<int> owner = engine::assignTilesOfGrid(grid, est, 3);
  const auto rankHalo = occ.estimateRankHalo(grid, cells, halo, owner, 3);
  std::vector<uint64_t> exact(3, 0);
  for (const auto& p : pts) {
    const int mine = owner[grid.tileOf(p.data())];
    grid.haloTiles(p.data(), halo, near);
    bool needs[3] = {false, false, false};
    for (size_t t : near) needs[owner[t]] = owner[t] != mine;
    for (int r = 0; r < 3; ++r) exact[size_t(r)] += needs[r];
  }
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(double(rankHalo[size_t(r)]), double(exact[size_t(r)]), 0.15 * double(exact[size_t(r)]) + 20) << "rank " << r;
  const auto f = engine::planFigures(est, owner, 3, rankHalo);
  EXPECT_EQ(f.points, pts.size());
  EXPECT_GE(f.balance, 1.0);
  EXPECT_LE(f.haloOverhead, f.tileHaloOverhead) << "a rank reads fewer points of others than its tiles' halos hold";
}

namespace {

/// This process as rank `me` of two, the other of which ended its step with `peerCode` and
/// message `peerMessage`.
class TwoRanks final : public engine::Ranks {
 public:
  TwoRanks(int me, int peerCode, std::string peerMessage = "")
      : me_(me), peer_(peerCode), peerMessage_(std::move(peerMessage)) {}
  int rank() const override { return me_; }
  int size() const override { return 2; }
  void broadcast(std::string&) const override {}
  std::vector<std::string> allGather(const std::string& mine) const override {
    return me_ == 0 ? std::vector<std::string>{mine, peerMessage_} : std::vector<std::string>{peerMessage_, mine};
  }
  int maxOver(int value) const override { return std::max(value, peer_); }

 private:
  int me_, peer_;
  std::string peerMessage_;
};

}  // namespace

TEST(RankPlan, EveryRankStopsWhenOneFailsAndRankZeroSaysWhy) {
  const auto bad = [] { throw InputError("scan.ply", "vertex 3: truncated"); };
  // Rank 1 failed on bad input: rank 0, which succeeded, stops with rank 1's code and message.
  try {
    engine::agreeOn(TwoRanks(0, 2, "scan.ply: vertex 3: truncated"), [] {});
    FAIL() << "no StoppedByPeer";
  } catch (const StoppedByPeer& e) {
    EXPECT_EQ(e.exitCode(), 2);
    EXPECT_FALSE(e.silent());
    EXPECT_STREQ(e.what(), "rank 1: scan.ply: vertex 3: truncated");
  }
  // Rank 0 failed: it rethrows its own error, which the CLI prints.
  EXPECT_THROW(engine::agreeOn(TwoRanks(0, 0), bad), InputError);
  EXPECT_THROW(engine::agreeOn(TwoRanks(0, 2, "scan.ply: vertex 3: truncated"), bad), InputError);
  // Rank 1 stops silently, whether it failed itself or rank 0 did: rank 0 speaks for the run.
  for (const int peer : {0, 2}) {
    try {
      engine::agreeOn(TwoRanks(1, peer, peer ? "scan.ply: vertex 3: truncated" : ""), bad);
      FAIL() << "no StoppedByPeer";
    } catch (const StoppedByPeer& e) {
      EXPECT_TRUE(e.silent());
      EXPECT_EQ(e.exitCode(), 2);
    }
  }
  try {
    engine::agreeOn(TwoRanks(1, 2, "scan.ply: vertex 3: truncated"), [] {});
    FAIL() << "no StoppedByPeer";
  } catch (const StoppedByPeer& e) {
    EXPECT_TRUE(e.silent());
    EXPECT_EQ(e.exitCode(), 2);
  }
  EXPECT_NO_THROW(engine::agreeOn(TwoRanks(0, 0), [] {}));
  EXPECT_NO_THROW(engine::agreeOn(TwoRanks(1, 0), [] {}));
}

TEST(RankPlan, AResumeReadsTheJournalOfEveryRank) {
  const std::string dir = testing::TempDir() + "mscale_rank_journals.work";
  RunContext ctx(1);
  {
    engine::WorkDir root(dir);
    EXPECT_TRUE(root.open("manifest 1\n", false, ctx).empty());
    root.markDone(3);
    engine::WorkDir other(dir);
    other.join(2);
    other.markDone(8);
    other.markDone(9);
  }
  engine::WorkDir again(dir);
  EXPECT_EQ(again.open("manifest 1\n", true, ctx), (std::set<uint64_t>{3, 8, 9}));
  again.remove();
}
