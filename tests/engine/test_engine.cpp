// The engine: halos reach every neighbour; records are bitwise the same for any tile size
// and thread count; a whole-object stage is refused.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "mscale/core/error.h"
#include "mscale/engine/engine.h"
#include "mscale/engine/tile_grid.h"
#include "mscale/io/scan_writer.h"
#include "support/test_support.h"

using namespace mscale;

TEST(TileGrid, HaloTilesAreExactlyTheTilesWithinReach) {
  Bounds3 b;
  const double lo[3] = {0, 0, 0}, hi[3] = {10, 7, 3};
  b.extend(lo), b.extend(hi);
  const engine::TileGrid g = engine::TileGrid::cover(b, b.min, 1.5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<size_t> halo;
  for (int t = 0; t < 2000; ++t) {
    const double p[3] = {10 * u(rng), 7 * u(rng), 3 * u(rng)};
    const double r = 0.1 + 2 * u(rng);
    g.haloTiles(p, r, halo);
    // Oracle: sample points of each tile box and see if any is within r (box distance).
    for (int64_t z = 0; z < g.dims[2]; ++z)
      for (int64_t y = 0; y < g.dims[1]; ++y)
        for (int64_t x = 0; x < g.dims[0]; ++x) {
          const size_t idx = g.indexOf({x, y, z});
          if (idx == g.tileOf(p)) continue;
          double d2 = 0;
          const int64_t c[3] = {x, y, z};
          for (int k = 0; k < 3; ++k) {
            const double b0 = g.origin[size_t(k)] + double(c[k]) * g.edge, b1 = b0 + g.edge;
            const double d = std::max({b0 - p[k], 0.0, p[k] - b1});
            d2 += d * d;
          }
          const bool listed = std::find(halo.begin(), halo.end(), idx) != halo.end();
          if (d2 < r * r * 0.999999) { EXPECT_TRUE(listed) << "tile " << idx << " within reach not listed"; }
          if (d2 > r * r * 1.000001) { EXPECT_FALSE(listed) << "tile " << idx << " out of reach listed"; }
        }
  }
}

namespace {

/// A test stage: for each point, the count of neighbours within R, the sum of their ids and
/// a hash of their squared distances in (distance, id) order. Any missing halo point or any
/// order change shows up in the record.
class NeighbourhoodDigest final : public engine::TileStage {
 public:
  explicit NeighbourhoodDigest(double r) : r_(r) {}
  std::string name() const override { return "digest"; }
  engine::StageNeeds needs() const override { return {engine::StageNeeds::Kind::Neighbourhood, r_}; }
  size_t recordBytes() const override { return 24; }
  std::string signature() const override { return "r=" + std::to_string(r_); }
  void computeRange(const engine::TileView& t, const engine::TileRecords& out) const override {
    std::vector<spatial::Neighbor> nb;
    for (size_t i = out.begin(); i < out.end(); ++i) {
      t.tree.radius(t.points.position(i), r_, nb);
      uint64_t rec[3] = {nb.size(), 0, 1469598103934665603ull};
      for (const auto& n : nb) {
        rec[1] += t.points.ids[n.index];
        uint64_t bits;
        std::memcpy(&bits, &n.d2, 8);
        rec[2] = (rec[2] ^ bits ^ t.points.ids[n.index]) * 1099511628211ull;
      }
      std::memcpy(out[i], rec, 24);
    }
  }

 private:
  double r_;
};

class WholeObject final : public engine::TileStage {
 public:
  std::string name() const override { return "whole"; }
  engine::StageNeeds needs() const override { return {engine::StageNeeds::Kind::WholeObject, 0}; }
  size_t recordBytes() const override { return 1; }
  std::string signature() const override { return ""; }
  void computeRange(const engine::TileView&, const engine::TileRecords&) const override {}
};

std::vector<unsigned char> runDigest(const std::string& input, const std::string& work, uint64_t tilePoints,
                                     unsigned threads, engine::RunStats* stats = nullptr) {
  engine::EngineOptions o;
  o.tilePoints = tilePoints;
  o.workDir = work;
  const RunContext context(threads);
  engine::Job job(context, input, o);
  job.scan();
  NeighbourhoodDigest stage(0.04);
  job.run(stage);
  std::vector<unsigned char> all;
  uint64_t next = 0;
  job.forEachChunk(1000, [&](const PointSet& p, const unsigned char* rec) {
    EXPECT_EQ(p.ids[0], next);  // input order
    next += p.size();
    all.insert(all.end(), rec, rec + p.size() * 24);
  });
  if (stats) *stats = job.stats();
  job.finish();
  return all;
}

}  // namespace

TEST(Engine, RecordsAreBitwiseIndependentOfTilesAndThreads) {
  const auto dir = test::tempDir("engine");
  // A noisy, unevenly dense cloud: a dense blob inside a sparse box, in shuffled order.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0.5, 0.05);
  PointSet p;
  for (int i = 0; i < 30000; ++i) {
    if (i % 3) p.positions.insert(p.positions.end(), {u(rng), u(rng), 0.3 * u(rng)});
    else p.positions.insert(p.positions.end(), {g(rng), g(rng), 0.15});
  }
  io::writeScan(dir + "/c.ply", p);
  engine::RunStats single, small;
  const auto reference = runDigest(dir + "/c.ply", dir + "/w0", 1u << 30, 1, &single);
  EXPECT_EQ(single.tiles, 1u);
  for (uint64_t tp : {500u, 3000u, 12000u})
    for (unsigned th : {1u, 2u}) {
      const auto got = runDigest(dir + "/c.ply", dir + "/w", tp, th, &small);
      EXPECT_GT(small.tiles, 1u);
      EXPECT_GT(small.haloPoints, 0u);
      ASSERT_EQ(got.size(), reference.size());
      EXPECT_TRUE(got == reference) << "tile points " << tp << ", threads " << th;
    }
  EXPECT_FALSE(test::fileExists(dir + "/w")) << "finish() removes the work folder";
}

namespace {
/// n uniform random points (seed) in the slab [0, 1] x [0, 1] x [0, 0.1], written to `path`.
void writeSlab(const std::string& path, int n, uint64_t seed) {
  PointSet p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) p.positions.insert(p.positions.end(), {u(rng), u(rng), 0.1 * u(rng)});
  io::writeScan(path, p);
}

/// Fails on the first range of the given tile's points; the other tiles compute.
class FailingStage final : public engine::TileStage {
 public:
  std::string name() const override { return "failing"; }
  engine::StageNeeds needs() const override { return {engine::StageNeeds::Kind::Neighbourhood, 0.04}; }
  size_t recordBytes() const override { return 8; }
  std::string signature() const override { return "failing"; }
  void computeRange(const engine::TileView& t, const engine::TileRecords& out) const override {
    if (++ranges_ == 5) throw NumericalError("a failing range");
    std::memset(out[out.begin()], 0, (out.end() - out.begin()) * 8);
  }

 private:
  mutable std::atomic<int> ranges_{0};
};
}  // namespace

TEST(Engine, AFailedTileStopsTheRunAndFreesTheTilesInFlight) {
  // An error (or a signal) inside one tile cancels the pipeline with other tiles in flight. The
  // sanitizer build's LeakSanitizer fails this executable if their points and records are not
  // freed (each interrupted analyze leaked about 5 MB per tile in flight).
  const auto dir = test::tempDir("engine");
  writeSlab(dir + "/c.ply", 20000, 3);
  engine::EngineOptions o;
  o.tilePoints = 1000;
  o.workDir = dir + "/w";
  const RunContext context(2);
  engine::Job job(context, dir + "/c.ply", o);
  job.scan();
  FailingStage stage;
  EXPECT_THROW(job.run(stage), NumericalError);
}

namespace {
/// NeighbourhoodDigest's records and signature, slowly (1 ms a range, so that both threads'
/// tiles are mid-way), and on the k-th range an interrupt request or an error.
class DigestCutShort final : public engine::TileStage {
 public:
  enum class Cut { Signal, Error };
  DigestCutShort(int k, Cut cut, Interrupter& interrupter) : k_(k), cut_(cut), interrupter_(interrupter) {}
  std::string name() const override { return digest_.name(); }
  engine::StageNeeds needs() const override { return digest_.needs(); }
  size_t recordBytes() const override { return digest_.recordBytes(); }
  std::string signature() const override { return digest_.signature(); }
  void computeRange(const engine::TileView& t, const engine::TileRecords& out) const override {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (++ranges_ == k_) {
      if (cut_ == Cut::Error) throw NumericalError("a failing range");
      interrupter_.request(2);
    }
    digest_.computeRange(t, out);
  }

 private:
  NeighbourhoodDigest digest_{0.04};
  int k_;
  Cut cut_;
  Interrupter& interrupter_;
  mutable std::atomic<int> ranges_{0};
};
}  // namespace

// A signal or an error at one of many points of a run, with tiles loading, computing and
// committing beside it, then --resume: the bits of the uninterrupted run. (The race that broke
// this, a commit cut short by the cancellation, is pinned down in test_tile_scheduler.cpp.)
TEST(Engine, AResumeAfterASignalOrAnErrorMidRunGivesTheUninterruptedBits) {
  const auto dir = test::tempDir("engine");
  writeSlab(dir + "/c.ply", 24000, 5);
  const auto reference = runDigest(dir + "/c.ply", dir + "/w0", 1u << 30, 1);
  int run = 0;
  for (const auto cut : {DigestCutShort::Cut::Signal, DigestCutShort::Cut::Error})
    for (int k : {3, 5, 8, 13, 21, 34}) {
      const std::string work = dir + "/w" + std::to_string(++run);
      engine::EngineOptions o;
      o.tilePoints = 2000;  // ranges of 256: 8 a tile
      o.workDir = work;
      {
        Interrupter interrupter;
        const RunContext context(2, interrupter);
        engine::Job job(context, dir + "/c.ply", o);
        job.scan();
        DigestCutShort stage(k, cut, interrupter);
        EXPECT_ANY_THROW(job.run(stage));
      }
      o.resume = true;
      const RunContext context(2);
      engine::Job job(context, dir + "/c.ply", o);
      job.scan();
      NeighbourhoodDigest stage(0.04);
      job.run(stage);
      std::vector<unsigned char> all;
      job.forEachChunk(5000, [&](const PointSet& c, const unsigned char* rec) { all.insert(all.end(), rec, rec + c.size() * 24); });
      job.finish();
      EXPECT_TRUE(all == reference) << (cut == DigestCutShort::Cut::Signal ? "signal" : "error") << " at range " << k;
    }
}

TEST(Engine, RefusesWholeObjectStages) {
  const auto dir = test::tempDir("engine");
  test::writeText(dir + "/a.xyz", "0 0 0\n1 1 1\n");
  engine::EngineOptions o;
  o.workDir = dir + "/w";
  const RunContext context;
  engine::Job job(context, dir + "/a.xyz", o);
  job.scan();
  WholeObject stage;
  try {
    job.run(stage);
    FAIL() << "a whole-object stage must be refused";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be streamed"), std::string::npos);
  }
}

// Under 7 distinct points the spacing cannot be estimated: the scan says so, and takes the
// bounds' diagonal over sqrt(points) (here sqrt(3) / sqrt(2)). Points that all coincide, and a
// scan whose every point has a NaN coordinate, are refused, naming the file.
TEST(Engine, ASpacingTooFewPointsToEstimateIsTheBoundsFallbackAndSaysSo) {
  const auto dir = test::tempDir("engine");
  // The scan of `text` as a.xyz, or its InputError's message ("" when it scanned).
  engine::ScanSummary s;
  auto scan = [&](const std::string& text) -> std::string {
    test::writeText(dir + "/a.xyz", text);
    engine::EngineOptions o;
    o.workDir = dir + "/w";
    const RunContext context;
    engine::Job job(context, dir + "/a.xyz", o);
    try {
      s = job.scan();
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  };
  std::string grid;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) grid += std::to_string(0.1 * i) + " " + std::to_string(0.1 * j) + " 0\n";
  ASSERT_EQ(scan("0 0 0\n1 1 1\n"), "");
  EXPECT_TRUE(s.spacingFromBounds);
  EXPECT_NEAR(s.spacing, std::sqrt(3.0) / std::sqrt(2.0), 1e-12);
  ASSERT_EQ(scan(grid), "");
  EXPECT_FALSE(s.spacingFromBounds);
  EXPECT_NEAR(s.spacing, 0.1, 0.02);
  for (const auto& [text, why] : {std::pair<const char*, const char*>{"2 2 2\n2 2 2\n2 2 2\n", "all 3 points coincide"},
                                  {"2 2 2\n", "a single point"},
                                  {"nan 0 0\n1 nan 1\n", "no points: all 2 have a NaN coordinate"}}) {
    const std::string refused = scan(text);
    EXPECT_NE(refused.find("a.xyz"), std::string::npos) << text << ": " << refused;
    EXPECT_NE(refused.find(why), std::string::npos) << text << ": " << refused;
  }
}

TEST(Engine, TileSizeFollowsTheMemoryBudget) {
  const auto dir = test::tempDir("engine");
  PointSet p;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 300; ++x) p.positions.insert(p.positions.end(), {x * 0.01, y * 0.01, 0.0});
  io::writeScan(dir + "/g.ply", p);
  auto tiles = [&](uint64_t mem) {
    engine::EngineOptions o;
    o.memoryBytes = mem;
    o.workDir = dir + "/w";
    const RunContext context(2);
    engine::Job job(context, dir + "/g.ply", o);
    job.scan();
    NeighbourhoodDigest stage(0.02);
    job.run(stage);
    const auto s = job.stats();
    job.finish();
    // Owned points per tile stay within budget / (tokens * bytes per point).
    EXPECT_LE(s.maxTilePoints, std::max<uint64_t>(4096, mem / 2 / (3 * (engine::kBytesPerTilePoint + 24))) * 2);
    return s.tiles;
  };
  EXPECT_EQ(tiles(1ull << 30), 1u);
  EXPECT_GT(tiles(8ull << 20), 4u);
}

TEST(Engine, ChunksCarryTheInputsAttributesAndTheJobKeepsItsFaces) {
  const auto dir = test::tempDir("engine");
  // A grid mesh with attributes of several on-disk types.
  const int side = 60;
  PointSet p;
  p.attributes = {{"red", ScalarType::UInt8, {}}, {"intensity", ScalarType::UInt16, {}},
                  {"confidence", ScalarType::Float32, {}}, {"scan", ScalarType::Int32, {}}};
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int i = y * side + x;
      p.positions.insert(p.positions.end(), {x * 0.01, y * 0.01, 0.002 * std::sin(x * 0.7)});
      p.attributes[0].values.push_back(i % 256);
      p.attributes[1].values.push_back(i * 17 % 65536);
      p.attributes[2].values.push_back(double(float(i * 0.001)));
      p.attributes[3].values.push_back(-i);
    }
  for (int y = 0; y + 1 < side; ++y)
    for (int x = 0; x + 1 < side; ++x) {
      const uint32_t a = uint32_t(y * side + x);
      p.faces.push_back({a, a + 1, a + uint32_t(side)});
      p.faces.push_back({a + 1, a + uint32_t(side) + 1, a + uint32_t(side)});
    }
  io::writeScan(dir + "/m.ply", p);
  PointSet bare;  // the same positions, nothing else
  bare.positions = p.positions;
  io::writeScan(dir + "/bare.ply", bare);
  std::vector<unsigned char> tiledRecords;
  for (uint64_t tilePoints : {300u, 1u << 30}) {
    engine::EngineOptions o;
    o.tilePoints = tilePoints;
    o.workDir = dir + "/w";
    const RunContext context(2);
    engine::Job job(context, dir + "/m.ply", o);
    job.scan();
    NeighbourhoodDigest stage(0.04);  // as runDigest
    job.run(stage);
    EXPECT_EQ(job.faces(), p.faces);
    std::vector<Attribute> got(p.attributes.size());
    std::vector<unsigned char> records;
    job.forEachChunk(777, [&](const PointSet& c, const unsigned char* rec) {
      ASSERT_EQ(c.attributes.size(), p.attributes.size());
      for (size_t a = 0; a < got.size(); ++a) {
        got[a].name = c.attributes[a].name;
        got[a].type = c.attributes[a].type;
        got[a].values.insert(got[a].values.end(), c.attributes[a].values.begin(), c.attributes[a].values.end());
      }
      records.insert(records.end(), rec, rec + c.size() * 24);
    });
    job.finish();
    for (size_t a = 0; a < got.size(); ++a) {
      EXPECT_EQ(got[a].name, p.attributes[a].name);
      EXPECT_EQ(got[a].type, p.attributes[a].type);
      EXPECT_EQ(got[a].values, p.attributes[a].values) << p.attributes[a].name << ", tile points " << tilePoints;
    }
    // Attributes ride along; they change no record.
    const auto bareRun = runDigest(dir + "/bare.ply", dir + "/w1", tilePoints, 2);
    EXPECT_TRUE(records == bareRun);
    // One tile is read from the scan's copy, rows of position and attributes, not from a
    // spill: the same records as the tiles.
    if (tiledRecords.empty()) tiledRecords = records;
    else EXPECT_TRUE(records == tiledRecords);
  }
}

namespace {
/// A stage slow enough (4 us a point) that a one-tile run of 256k points lasts a second.
class SlowStage final : public engine::TileStage {
 public:
  std::string name() const override { return "slow"; }
  engine::StageNeeds needs() const override { return {engine::StageNeeds::Kind::Neighbourhood, 0.04}; }
  size_t recordBytes() const override { return 1; }
  std::string signature() const override { return "slow"; }
  void computeRange(const engine::TileView&, const engine::TileRecords& out) const override {
    std::this_thread::sleep_for(std::chrono::microseconds(4 * (out.end() - out.begin())));
    std::memset(out[out.begin()], 0, out.end() - out.begin());
  }
};
}  // namespace

// Progress comes by range of points, not by tile: a scan of one tile reported nothing between
// 0 and its end (a Python callback got two calls in a 6 s analyze).
TEST(Engine, AOneTileRunReportsProgressWhileItComputes) {
  const auto dir = test::tempDir("engine_progress");
  writeSlab(dir + "/s.ply", 256000, 5);
  RunContext context(1);
  std::vector<std::pair<uint64_t, uint64_t>> seen;
  context.setProgressSink([&](const ProgressUpdate& u) {
    if (u.label == "slow") seen.emplace_back(u.done, u.total);
  });
  engine::EngineOptions o;
  o.workDir = dir + "/w";
  engine::Job job(context, dir + "/s.ply", o);
  job.scan();
  SlowStage stage;
  job.run(stage);
  EXPECT_EQ(job.stats().tiles, 1u);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), std::make_pair(uint64_t(256000), uint64_t(256000)));
  size_t between = 0;
  for (const auto& [done, total] : seen) between += done > 0 && done < total;
  EXPECT_GE(between, 2u) << seen.size() << " reports";
  job.finish();
}
