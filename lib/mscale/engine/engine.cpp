#include "mscale/engine/engine.h"

#include <fcntl.h>
#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <filesystem>
#include <memory>
#include <set>

#include "mscale/core/error.h"
#include "mscale/core/huge_pages.h"
#include "mscale/core/progress.h"
#include "mscale/core/radix_sort.h"
#include "mscale/core/raw_file.h"
#include "mscale/core/units.h"
#include "mscale/engine/tile_grid.h"
#include "mscale/engine/tile_scheduler.h"
#include "mscale/engine/wire.h"
#include "mscale/engine/work_dir.h"
#include "mscale/io/memory_reader.h"
#include "mscale/io/scan_reader.h"
#include "mscale/spatial/spacing.h"

namespace mscale::engine {

namespace {

constexpr size_t kReadChunk = 1 << 16;
/// Chunks the scan's pipeline holds at once, and the buffers of its ring. As many buffers as
/// tokens, and a last stage that takes them in order: the live chunks are always the latest
/// ones, so the buffer a new chunk takes is free.
constexpr size_t kScanChunksInFlight = 4;

/// A spilled point: id, position and (optionally) normal, plus whether its tile owns it.
struct SpillRecord {
  uint64_t id;  // bit 63: halo point
  double xyz[3];
  float n[3];
};
constexpr uint64_t kHaloBit = 1ull << 63;

struct Block {
  uint64_t offset;
  uint32_t count;
  uint32_t file;  // the spill file: the rank that spilled the block (0 in one process)
};

/// The tiling of a run, fixed before any point is binned, and the manifest that names it.
struct TilePlan {
  double halo = 0;  // each tile also gets the points within this distance of its box
  size_t recordBytes = 0;
  uint64_t tilePoints = 0;  // owned points per tile aimed at
  TileGrid grid;
  std::string manifest;
  std::vector<int> owner;  // the rank of each tile (distributed runs and --plan-only only)
  PlanFigures figures;     // what the ranks' plan asks of each rank
};

/// Where pass 2 left each tile's points in the spill files.
struct SpilledTiles {
  std::vector<std::vector<Block>> blocks;
  std::vector<uint64_t> points;  // owned and halo
  std::vector<uint64_t> owned;
  /// One tile owning every point (a scan within the budget): pass 2 spilled nothing, and pass
  /// 3 reads the tile from the scan's copy of the points, in input order. The points, their ids
  /// and so the records are the spilled tile's.
  bool inScanCopy = false;
  size_t count() const { return blocks.size(); }
};

/// The 21 low bits of x moved to bits 0, 3, 6, ..., 60.
uint64_t spreadBits(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

/// The Morton code (21 bits per axis, x the most significant of each triple) of a point's
/// position in its tile's box.
uint64_t mortonInTile(const double* xyz, const TileGrid& grid) {
  const double lo[3] = {grid.origin[0], grid.origin[1], grid.origin[2]};
  uint64_t c[3];
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor((xyz[k] - lo[k]) / grid.edge);
    const double u = (xyz[k] - lo[k]) / grid.edge - f;
    c[k] = uint64_t(std::clamp(u, 0.0, 1.0) * 2097151.0);
  }
  return spreadBits(c[0]) << 2 | spreadBits(c[1]) << 1 | spreadBits(c[2]);
}

/// Pass 3's steps over the spill files of pass 2, into results.bin and the journal.
class SpilledTileSteps final : public TileSteps {
 public:
  SpilledTileSteps(const TileStage& stage, const TilePlan& plan, const SpilledTiles& spilled,
                   const std::vector<std::unique_ptr<RawFile>>& spill, const RawFile* scanCopy, size_t pointBytes,
                   RawFile& results, WorkDir& work, bool withNormals, Progress& progress,
                   const Interrupter& interrupter)
      : stage_(stage), recordBytes_(plan.recordBytes), grid_(plan.grid), spilled_(spilled), spill_(spill),
        scanCopy_(scanCopy), pointBytes_(pointBytes), results_(results), work_(work), withNormals_(withNormals),
        progress_(progress), interrupter_(interrupter) {}

  void load(size_t tile, TileWork& work) const override {
    work.tile = tile;
    if (spilled_.inScanCopy) return loadScanCopy(work);
    const size_t n = spilled_.points[tile];
    // Not a vector: every record is read, and zeroing them first was a page fault per 4 kB.
    std::unique_ptr<SpillRecord[]> recs(new SpillRecord[n]);
    size_t at = 0;
    for (const Block& b : spilled_.blocks[tile]) {
      spill_[b.file]->preadAll(&recs[at], b.count * sizeof(SpillRecord), b.offset);
      at += b.count;
    }
    // Owned points first, then the halo; each part in Morton order of its position in the
    // tile box so that queries walk the tree coherently. Order never changes a record:
    // neighbours are always sorted by (distance, id). The index breaks ties between keys.
    std::vector<std::pair<uint64_t, uint32_t>> keys(n);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
      keys[i] = {(recs[i].id & kHaloBit) | (mortonInTile(recs[i].xyz, grid_) >> 1), uint32_t(i)};
    });
    placeInKeyOrder(keys, work.points, [&](uint32_t source, size_t i, PointSet& p) {
      const SpillRecord& r = recs[source];
      p.ids[i] = r.id & ~kHaloBit;
      std::memcpy(&p.positions[3 * i], r.xyz, 24);
      if (withNormals_) std::memcpy(&p.normals[3 * i], r.n, 12);
    });
    // Owned points sort before the halo (its bit is the key's top bit).
    work.owned = 0;
    while (work.owned < n && !(recs[keys[work.owned].second].id & kHaloBit)) ++work.owned;
  }

  /// The tile's points in the order of `keys`, made as keys[i] = (key, i) and sorted here by key,
  /// stably: their (key, i) order, the one order whatever the threads. Point i is then source
  /// keys[i].second, whose id, position and normal `place(source, i, points)` writes.
  template <class Place>
  void placeInKeyOrder(std::vector<std::pair<uint64_t, uint32_t>>& keys, PointSet& points, Place place) const {
    stableRadixSort(keys, [](const std::pair<uint64_t, uint32_t>& k) { return k.first; });
    const size_t n = keys.size();
    resizeInParallel(points.positions, 3 * n);
    resizeInParallel(points.ids, n);
    if (withNormals_) resizeInParallel(points.normals, 3 * n);
    tbb::parallel_for(size_t(0), n, [&](size_t i) { place(keys[i].second, i, points); });
  }

  /// The one tile of a scan within the budget: every point, owned, its row as id, read from
  /// the scan's copy into the same Morton order as a spilled tile's.
  void loadScanCopy(TileWork& work) const {
    const size_t n = spilled_.points[work.tile];
    std::unique_ptr<double[]> xyz(new double[3 * n]);
    std::unique_ptr<float[]> normals(withNormals_ ? new float[3 * n] : nullptr);
    std::vector<std::pair<uint64_t, uint32_t>> keys;
    resizeInParallel(keys, n);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kReadChunk), [&](const tbb::blocked_range<size_t>& r) {
      std::vector<unsigned char> buf(r.size() * pointBytes_);
      scanCopy_->preadAll(buf.data(), buf.size(), r.begin() * pointBytes_);
      for (size_t i = r.begin(); i < r.end(); ++i) {
        const unsigned char* row = buf.data() + (i - r.begin()) * pointBytes_;
        std::memcpy(&xyz[3 * i], row, 24);
        if (withNormals_) std::memcpy(&normals[3 * i], row + 24, 12);
        keys[i] = {mortonInTile(&xyz[3 * i], grid_) >> 1, uint32_t(i)};
      }
    });
    placeInKeyOrder(keys, work.points, [&](uint32_t row, size_t i, PointSet& p) {
      p.ids[i] = row;
      std::memcpy(&p.positions[3 * i], &xyz[3 * size_t(row)], 24);
      if (withNormals_) std::memcpy(&p.normals[3 * i], &normals[3 * size_t(row)], 12);
    });
    work.owned = n;
  }

  void compute(TileWork& work) const override {
    // The tree and the stage's tile context are built whole even under a cancellation
    // (runToItsEnd): the ranges below read them. A range left unrun leaves its records unset,
    // which is safe: the tile of a cancelled run is not committed.
    std::unique_ptr<spatial::KdTree> tree;
    std::shared_ptr<const TileContext> context;
    runToItsEnd([&] {
      tree = std::make_unique<spatial::KdTree>(work.points.positions.data(), work.points.ids.data(), work.points.size());
      context = stage_.prepareTile(TileView{work.points, work.owned, *tree});
      resizeInParallel(work.records, work.owned * recordBytes_);
    });
    TileView view{work.points, work.owned, *tree};
    view.context = context.get();
    // Each point's record depends only on its neighbours, so the split into ranges cannot
    // change any bit. Ranges of 128 to 256 points (simple_partitioner): the auto partitioner
    // made 64 ranges a thread, 15,625 points of a 1M-point tile on one thread, half a second
    // of analyze between two checks of the interrupter and two steps of the progress.
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, work.owned, 256),
        [&](const tbb::blocked_range<size_t>& r) {
          // A signal stops a tile within one range: the unfinished tile is not journaled, so
          // --resume recomputes it.
          interrupter_.check();
          stage_.computeRange(view, TileRecords(work.records.data() + r.begin() * recordBytes_, r.begin(), r.end(),
                                                recordBytes_));
          // By range, not by tile: a scan of one tile would show nothing until its end.
          progress_.add(r.size());
        },
        tbb::simple_partitioner());
  }

  void commit(const TileWork& work) override {
    // Records by id, then runs of consecutive ids with one pwrite each.
    const auto& ids = work.points.ids;
    std::vector<uint32_t> byId(work.owned);
    const auto [lo, hi] = std::minmax_element(ids.begin(), ids.begin() + ptrdiff_t(work.owned));
    const bool oneRun = work.owned > 0 && *hi - *lo + 1 == work.owned;
    if (oneRun) {
      // Distinct ids filling [lo, hi]: the order by id is the inverse permutation.
      const uint64_t first = *lo;
      tbb::parallel_for(size_t(0), work.owned, [&](size_t i) { byId[ids[i] - first] = uint32_t(i); });
    } else {
      std::iota(byId.begin(), byId.end(), 0u);
      // Owned ids are distinct: the parallel sort gives the one order.
      tbb::parallel_sort(byId.begin(), byId.end(), [&](uint32_t a, uint32_t b) { return ids[a] < ids[b]; });
    }
    // Records are gathered into pieces of at most kRunBytes and written from buffers that are
    // not zeroed: a whole tile's run (a one-tile scan) would otherwise be a second copy of its
    // records, zeroed and faulted in page by page.
    constexpr size_t kRunBytes = size_t(8) << 20;
    auto gather = [&](size_t a, size_t b, unsigned char* run) {
      for (size_t i = a; i < b; ++i)
        std::memcpy(&run[(i - a) * recordBytes_], work.records.data() + size_t(byId[i]) * recordBytes_, recordBytes_);
    };
    if (oneRun) {
      // One run: its pieces (1 MB) are gathered and written on every thread, each thread from
      // its own buffer, each piece at its own offset.
      const size_t perPiece = std::max<size_t>(1, (kRunBytes / 8) / recordBytes_);
      const size_t pieces = (work.owned + perPiece - 1) / perPiece;
      tbb::enumerable_thread_specific<std::unique_ptr<unsigned char[]>> buffers;
      tbb::parallel_for(size_t(0), pieces, [&](size_t piece) {
        auto& run = buffers.local();
        if (!run) run.reset(new unsigned char[perPiece * recordBytes_]);
        const size_t a = piece * perPiece, b = std::min(work.owned, a + perPiece);
        gather(a, b, run.get());
        results_.pwriteAll(run.get(), (b - a) * recordBytes_, ids[byId[a]] * recordBytes_);
      });
    } else {
      // Runs of consecutive ids, one buffer allocated once; each run gathered on every thread.
      const size_t perPiece = std::max<size_t>(1, kRunBytes / recordBytes_);
      std::unique_ptr<unsigned char[]> run(new unsigned char[std::min(work.owned, perPiece) * recordBytes_]);
      for (size_t a = 0; a < work.owned;) {
        size_t b = a + 1;
        while (b < work.owned && b - a < perPiece && ids[byId[b]] == ids[byId[b - 1]] + 1) ++b;
        tbb::parallel_for(tbb::blocked_range<size_t>(a, b, 4096), [&](const tbb::blocked_range<size_t>& r) {
          gather(r.begin(), r.end(), run.get() + (r.begin() - a) * recordBytes_);
        });
        results_.pwriteAll(run.get(), (b - a) * recordBytes_, ids[byId[a]] * recordBytes_);
        a = b;
      }
    }
    work_.markDone(work.tile);
  }

 private:
  const TileStage& stage_;
  const size_t recordBytes_;
  const TileGrid& grid_;
  const SpilledTiles& spilled_;
  const std::vector<std::unique_ptr<RawFile>>& spill_;
  const RawFile* scanCopy_;  // the one tile's source (SpilledTiles::inScanCopy), else null
  const size_t pointBytes_;
  RawFile& results_;
  WorkDir& work_;
  const bool withNormals_;
  Progress& progress_;
  const Interrupter& interrupter_;
};

}  // namespace

struct Job::Impl {
  const RunContext& ctx;
  std::string input;
  const PointSet* memory = nullptr;  // a library caller's points instead of the file `input`
  EngineOptions opt;
  WorkDir work;
  bool hasNormals = false;
  size_t recordBytes = 0;
  bool ran = false;
  bool keepWork = false;  // once tiles are computed, the folder is what --resume needs
  bool opened = false;    // the work folder is this run's (started afresh or resumed)
  bool finished = false;
  bool endAgreed = false;  // a distributed job reached its last agreement (finish, or a failed one)
  /// The scan's copy of the points, beside the work folder until run() has opened it: a
  /// refused --resume must leave the folder exactly as it was.
  std::string scanPath() const { return opt.workDir + ".points.tmp"; }

  Impl(const RunContext& c, std::string in, EngineOptions o)
      : ctx(c), input(std::move(in)), opt(std::move(o)), work(opt.workDir) {}
  /// The input's per-point attributes ride in the work copy of the points, in their own types,
  /// after the position and normal, so that forEachChunk hands them to the writer in input order.
  std::vector<std::pair<std::string, ScalarType>> attributes;
  size_t attributeBytes = 0;
  std::vector<Triangle> faces;
  size_t pointBytes() const { return (hasNormals ? 36 : 24) + attributeBytes; }
  /// The scan's header into the summary, and the row layout of the work copy it implies.
  void takeHeader(const io::ScanHeader& h, ScanSummary& s) {
    s.header = h;
    hasNormals = h.hasNormals;
    attributes = h.attributes;
    attributeBytes = 0;
    for (const auto& a : attributes) attributeBytes += scalarSize(a.second);
  }
  /// Pass 3 over the tiles that own points, are in no journal (`done`) and are this rank's
  /// (`owner[t] == me`; every tile when `owner` is empty), through the scheduler; reads the
  /// spill files of ranks [0, spillFiles), writes results.bin and the journal.
  void computeTiles(const TileStage& stage, const TilePlan& plan, const SpilledTiles& spilled,
                    const std::set<uint64_t>& done, const std::vector<int>& owner, int me, uint32_t spillFiles,
                    RunStats& stats);
  /// A chunk's points as rows of the work copy: position, normal, attributes in their types.
  void packRows(const PointSet& chunk, std::vector<unsigned char>& buf) const;
  uint64_t tilesInFlight() const { return engine::tilesInFlight(ctx.threads()); }

  /// Tile size, occupancy, grid and manifest, from the scan's copy of the points; for `ranks`
  /// > 0, the tiles' ranks and the plan's figures too.
  TilePlan planTiles(const TileStage& stage, const ScanSummary& s, int ranks) const;
  /// Opens the work folder for the plan's manifest, moves the scanned points in and sizes
  /// results.bin; returns the tiles the journal has finished.
  std::set<uint64_t> openWork(const TilePlan& plan, const ScanSummary& s);
  /// Pass 2: spills every point of [begin, end) into its own tile and into the halos of tiles
  /// within reach, in input order, into the spill file `file` (a rank's own in a distributed run).
  SpilledTiles spillPoints(const TilePlan& plan, const ScanSummary& s, RunStats& stats, uint64_t begin, uint64_t end,
                           uint32_t file) const;
  std::string spillPath(uint32_t file) const { return work.file("spill." + std::to_string(file) + ".bin"); }
  bool distributed() const { return opt.ranks && opt.ranks->size() > 1; }
  /// agreeOn for this job's steps. A failed agreement ends the job on every rank at once, so
  /// that the destructors do not vote again: only a rank that failed outside an agreement
  /// votes, in its destructor, in the agreement the others are in.
  void agree(const std::function<void()>& step) {
    try {
      agreeOn(*opt.ranks, step);
    } catch (...) {
      endAgreed = true;
      throw;
    }
  }
  bool root() const { return !opt.ranks || opt.ranks->root(); }
};

Job::Job(const RunContext& context, std::string input, EngineOptions options)
    : impl_(new Impl(context, std::move(input), std::move(options))) {
  if (impl_->opt.workDir.empty()) throw UsageError("engine: no work folder given");
}

Job::Job(const RunContext& context, const PointSet& points, std::string name, EngineOptions options)
    : Job(context, std::move(name), std::move(options)) {
  if (impl_->opt.resume) throw UsageError(impl_->input + ": a run over points in memory cannot be resumed");
  impl_->memory = &points;
}

Job::~Job() {
  // A distributed job that fails before finish() (rank 0's write, say) still takes part in the
  // agreement at its end, as a failure: the ranks waiting in finish() stop instead of hanging.
  if (impl_->distributed() && !impl_->endAgreed) {
    try {
      // No message: this rank printed its own error (or, for a usage or input error, every
      // rank met the same one and rank 0 printed it).
      if (impl_->opt.ranks->maxOver(1) != 0) (void)impl_->opt.ranks->allGather("");
    } catch (...) {
    }
  }
  // A run that failed before computing anything leaves nothing to resume: clean up. One that
  // failed later keeps its journal for --resume (a SIGKILL skips this, harmlessly).
  // A refused --resume never opened the folder: it stays as it was, for the right --resume.
  // Only rank 0 scans: another rank's job never touches the scan's copy.
  if (impl_->root()) ::unlink(impl_->scanPath().c_str());
  if (!impl_->finished && impl_->opened && !impl_->keepWork) impl_->work.remove();
}

static double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

void putSummary(WireWriter& w, const ScanSummary& s) {
  const io::ScanHeader& h = s.header;
  w.put(s.input).put(h.format).put(h.variant).put(h.records).put(h.recordsKnown).put(h.faceRecords);
  w.put(uint64_t(h.attributes.size()));
  for (const auto& a : h.attributes) w.put(a.first).put(a.second);
  w.put(h.hasNormals).put(h.viewpoint.has_value()).put(h.viewpoint.value_or(std::array<double, 3>{}));
  w.put(h.width).put(h.height).put(h.comments);
  w.put(s.points).put(s.nanDropped).put(s.normalsNone).put(s.faces).put(s.bounds).put(s.spacing).put(s.spacingFromBounds);
}

void getSummary(WireReader& r, ScanSummary& s) {
  io::ScanHeader& h = s.header;
  r.get(s.input), r.get(h.format), r.get(h.variant), r.get(h.records), r.get(h.recordsKnown), r.get(h.faceRecords);
  uint64_t n;
  r.get(n);
  h.attributes.resize(size_t(n));
  for (auto& a : h.attributes) r.get(a.first), r.get(a.second);
  bool hasViewpoint;
  std::array<double, 3> viewpoint;
  r.get(h.hasNormals), r.get(hasViewpoint), r.get(viewpoint);
  if (hasViewpoint) h.viewpoint = viewpoint;
  r.get(h.width), r.get(h.height), r.get(h.comments);
  r.get(s.points), r.get(s.nanDropped), r.get(s.normalsNone), r.get(s.faces), r.get(s.bounds), r.get(s.spacing), r.get(s.spacingFromBounds);
}

}  // namespace

const ScanSummary& Job::scan() {
  impl_->ctx.run([this] {
    if (!impl_->distributed()) return scanInArena();
    const Ranks& ranks = *impl_->opt.ranks;
    if (scanSlices(ranks)) return;
    // A text input, a compressed PCD or a mesh can be read only from its start: rank 0 reads
    // it once into the work copy; every rank then has the summary, and reads its slice of
    // that copy in pass 2.
    impl_->agree([&] {
      if (ranks.root()) scanInArena();
    });
    WireWriter w;
    if (ranks.root()) putSummary(w, summary_);
    ranks.broadcast(w.bytes());
    if (!ranks.root()) {
      WireReader r(w.bytes());
      getSummary(r, summary_);
      impl_->takeHeader(summary_.header, summary_);
    }
  });
  return summary_;
}

namespace {

/// What one rank's slice of the input held.
struct SliceCount {
  uint64_t kept = 0, nanDropped = 0, normalsNone = 0;
  Bounds3 bounds;
};

/// Why a scan has no points to compute on.
std::string noPoints(const ScanSummary& s) {
  if (s.nanDropped == 0) return "no points";
  return "no points: all " + std::to_string(s.nanDropped) + " have a NaN coordinate";
}

/// The spacing estimate, or a fallback where the sample cannot give one (s.spacingFromBounds).
void setSpacing(double sampled, ScanSummary& s) {
  s.spacingFromBounds = !(sampled > 0);
  if (!s.spacingFromBounds) {
    s.spacing = sampled;
    return;
  }
  // Coinciding points have no surface, no scale and no normal: nothing can be computed.
  if (s.bounds.min == s.bounds.max)
    throw InputError(s.input, s.points == 1 ? "a single point: there is no surface to compute on"
                                            : "all " + std::to_string(s.points) + " points coincide: there is no surface to compute on");
  s.spacing = s.bounds.diagonal() / std::sqrt(double(s.points));
  if (!(s.spacing > 0)) throw InputError(s.input, "the points' extent is too small for double precision");
}

}  // namespace

void Job::Impl::packRows(const PointSet& chunk, std::vector<unsigned char>& buf) const {
  const size_t n = chunk.size();
  buf.resize(n * pointBytes());
  for (size_t i = 0; i < n; ++i) {
    unsigned char* r = buf.data() + i * pointBytes();
    std::memcpy(r, chunk.position(i), 24);
    if (hasNormals) std::memcpy(r + 24, chunk.normal(i), 12);
    unsigned char* at = r + (hasNormals ? 36 : 24);
    for (size_t a = 0; a < attributes.size(); ++a) {
      storeScalar(at, attributes[a].second, chunk.attributes[a].values[i]);
      at += scalarSize(attributes[a].second);
    }
  }
}

bool Job::scanSlices(const Ranks& ranks) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t me = uint64_t(ranks.rank()), P = uint64_t(ranks.size());
  std::unique_ptr<io::ScanReader> reader;
  bool sliced = false;
  m.agree([&] {
    if (m.memory) return;
    reader = io::openScan(m.input);
    const io::ScanHeader& h = reader->header();
    sliced = h.recordsKnown && h.faceRecords == 0 && reader->readSlice(h.records * me / P, h.records * (me + 1) / P);
  });
  if (ranks.maxOver(sliced ? 0 : 1) != 0) return false;  // all ranks slice, or none

  summary_.input = m.input;
  m.takeHeader(reader->header(), summary_);
  const size_t rowBytes = m.pointBytes();
  // This rank's slice goes into a piece of its own beside the work folder, removed on the way out.
  const std::string piece = m.opt.workDir + ".points." + std::to_string(me) + ".tmp";
  const std::unique_ptr<const std::string, void (*)(const std::string*)> removePiece(
      &piece, [](const std::string* path) { ::unlink(path->c_str()); });
  SliceCount mine;
  m.agree([&] {
    RawFile out(piece, O_WRONLY | O_CREAT | O_TRUNC);
    const uint64_t records = summary_.header.records;
    Progress progress(m.ctx, "scan " + m.input, records * (me + 1) / P - records * me / P, "points");
    PointSet chunk;
    std::vector<unsigned char> buf;
    while (const size_t n = reader->read(chunk, kReadChunk)) {
      m.ctx.checkInterrupt();
      mine.bounds.extend(chunk.bounds());
      m.packRows(chunk, buf);
      out.pwriteAll(buf.data(), buf.size(), mine.kept * rowBytes);
      mine.kept += n;
      progress.add(n);
    }
    progress.finish();
    mine.nanDropped = reader->nanDropped();
    mine.normalsNone = reader->normalsNone();
    // The last slice ends with the body: the format's checks of what follows it run here.
    if (me == P - 1) (void)reader->readFaces();
  });

  // Rank r's points are the rows [offset, offset + kept) of the whole, in input order.
  uint64_t offset = 0;
  {
    WireWriter w;
    w.put(mine);
    const std::vector<std::string> all = ranks.allGather(w.bytes());
    for (uint64_t q = 0; q < P; ++q) {
      WireReader r(all[q]);
      SliceCount c;
      r.get(c);
      if (q < me) offset += c.kept;
      summary_.points += c.kept;
      summary_.nanDropped += c.nanDropped;
      summary_.normalsNone += c.normalsNone;
      summary_.bounds.extend(c.bounds);
    }
  }
  if (summary_.points == 0) throw InputError(m.input, noPoints(summary_));
  // The one work copy: sized by rank 0, then filled by every rank at its rows, which also
  // gives each rank its share of the spacing sample (the rows one sampler would keep).
  m.agree([&] {
    if (ranks.root()) RawFile(m.scanPath(), O_RDWR | O_CREAT | O_TRUNC).truncate(summary_.points * rowBytes);
  });
  const uint64_t stride = spatial::samplerStride(summary_.points);
  std::vector<double> sample;
  m.agree([&] {
    const RawFile in(piece, O_RDONLY);
    RawFile out(m.scanPath(), O_RDWR);
    std::vector<unsigned char> buf;
    for (uint64_t i = 0; i < mine.kept; i += kReadChunk) {
      m.ctx.checkInterrupt();
      const size_t n = size_t(std::min<uint64_t>(kReadChunk, mine.kept - i));
      buf.resize(n * rowBytes);
      in.preadAll(buf.data(), buf.size(), i * rowBytes);
      out.pwriteAll(buf.data(), buf.size(), (offset + i) * rowBytes);
      for (size_t j = 0; j < n; ++j)
        if ((offset + i + j) % stride == 0) {
          double p[3];
          std::memcpy(p, buf.data() + j * rowBytes, 24);
          sample.insert(sample.end(), p, p + 3);
        }
    }
  });
  {
    const std::string bytes(reinterpret_cast<const char*>(sample.data()), sample.size() * sizeof(double));
    std::vector<double> all;
    for (const std::string& part : ranks.allGather(bytes)) {
      const size_t at = all.size();
      all.resize(at + part.size() / sizeof(double));
      std::memcpy(all.data() + at, part.data(), part.size());
    }
    const size_t n = all.size() / 3;
    const double sampled = n ? spatial::spacingOfPoints(all.data(), n, double(n) / double(summary_.points)) : std::nan("");
    setSpacing(sampled, summary_);
  }
  stats_.scanSeconds = secondsSince(t0);
  return true;
}

void Job::scanInArena() {
  const auto t0 = std::chrono::steady_clock::now();
  // The work folder is opened (and, without --resume, emptied) by run(); the scan writes its
  // copy of the points beside it first, so that it touches nothing a --resume needs.
  auto reader = impl_->memory ? io::readMemory(*impl_->memory, impl_->input) : io::openScan(impl_->input);
  summary_.input = impl_->input;
  impl_->takeHeader(reader->header(), summary_);
  const std::string pointsPath = impl_->scanPath();
  // Written at each chunk's row from the pipeline's parallel stage (pwrite: no shared offset).
  RawFile out(pointsPath, O_WRONLY | O_CREAT | O_TRUNC);
  spatial::SpacingSampler sampler;
  Progress progress(impl_->ctx, "scan " + impl_->input, summary_.header.recordsKnown ? summary_.header.records : 0,
                    "points");
  // Three stages over chunks: the reader parses one (and gives it its first row) while others
  // are packed into rows and written at their place, and the last takes their bounds and
  // spacing sample. The first and last stages take the chunks in input order: the work copy
  // and the spacing sample are the serial loop's.
  struct Chunk {
    PointSet points;
    uint64_t firstRow = 0;
    Bounds3 bounds;
    std::vector<unsigned char> rows;
  };
  uint64_t rowsRead = 0;
  std::vector<Chunk> ring(kScanChunksInFlight);
  size_t next = 0;
  tbb::parallel_pipeline(
      kScanChunksInFlight,
      tbb::make_filter<void, Chunk*>(tbb::filter_mode::serial_in_order,
                                     [&](tbb::flow_control& fc) -> Chunk* {
                                       Chunk* c = &ring[next++ % ring.size()];
                                       if (!reader->read(c->points, kReadChunk)) {
                                         fc.stop();
                                         return nullptr;
                                       }
                                       c->firstRow = rowsRead;
                                       rowsRead += c->points.size();
                                       return c;
                                     }) &
          tbb::make_filter<Chunk*, Chunk*>(tbb::filter_mode::parallel,
                                           [&](Chunk* c) {
                                             c->bounds = c->points.bounds();
                                             impl_->packRows(c->points, c->rows);
                                             out.pwriteAll(c->rows.data(), c->rows.size(), c->firstRow * impl_->pointBytes());
                                             return c;
                                           }) &
          tbb::make_filter<Chunk*, void>(tbb::filter_mode::serial_in_order, [&](Chunk* c) {
            impl_->ctx.checkInterrupt();
            const size_t n = c->points.size();
            summary_.bounds.extend(c->bounds);
            sampler.add(c->points.positions.data(), n);
            summary_.points += n;
            progress.add(n);
          }));
  progress.finish();
  // The rest of the file (faces, other elements) is read too: a broken tail must fail the
  // run, not slip through into an output that looks complete.
  impl_->faces = reader->readFaces();
  summary_.faces = impl_->faces.size();
  summary_.nanDropped = reader->nanDropped();
  summary_.normalsNone = reader->normalsNone();
  if (summary_.points == 0) throw InputError(impl_->input, noPoints(summary_));
  setSpacing(sampler.spacing(), summary_);
  stats_.scanSeconds = secondsSince(t0);
}

TilePlan Job::Impl::planTiles(const TileStage& stage, const ScanSummary& s, int ranks) const {
  const StageNeeds needs = stage.needs();
  if (needs.kind == StageNeeds::Kind::WholeObject)
    throw UsageError("stage '" + stage.name() + "' needs the whole object at once and cannot be streamed in tiles");
  TilePlan plan;
  plan.halo = needs.kind == StageNeeds::Kind::Pointwise ? 0.0 : needs.supportRadius;
  if (!(plan.halo >= 0) || !std::isfinite(plan.halo))
    throw UsageError("stage '" + stage.name() + "': invalid support radius");
  plan.recordBytes = stage.recordBytes();

  plan.tilePoints = opt.tilePoints ? opt.tilePoints : tilePointsFor(opt.memoryBytes, ctx.threads(), plan.recordBytes);

  // Occupancy at fine resolution decides the tile edge (power-of-two multiple of a fine cell).
  OccupancyCounter occ(s.bounds);
  // A scan within one tile's budget is one tile whatever its occupancy (its fullest tile at
  // the largest edge holds every point): one process plans it without reading the points.
  if (ranks > 0 || s.points > plan.tilePoints) {
    RawFile pf(scanPath(), O_RDONLY);
    std::vector<unsigned char> buf;
    for (uint64_t i = 0; i < s.points; i += kReadChunk) {
      const size_t n = size_t(std::min<uint64_t>(kReadChunk, s.points - i));
      buf.resize(n * pointBytes());
      pf.preadAll(buf.data(), buf.size(), i * pointBytes());
      for (size_t j = 0; j < n; ++j) {
        double p[3];
        std::memcpy(p, buf.data() + j * pointBytes(), 24);
        occ.add(p);
      }
    }
  }
  const int minCells = int(std::ceil(plan.halo / occ.cellSize()));
  const int cells = occ.chooseTileCells(plan.tilePoints, std::max(1, minCells));
  plan.grid = TileGrid::cover(s.bounds, occ.origin(), occ.cellSize() * cells);
  if (ranks > 0) {
    const std::vector<TileEstimate> estimates = occ.estimateTiles(plan.grid, cells, plan.halo);
    plan.owner = assignTilesOfGrid(plan.grid, estimates, ranks);
    plan.figures = planFigures(estimates, plan.owner, ranks, occ.estimateRankHalo(plan.grid, cells, plan.halo, plan.owner, ranks));
  }

  // The manifest: everything the records depend on. Tiling is included because the journal
  // names tiles by index.
  char manifest[1024];
  std::snprintf(manifest, sizeof manifest,
                "mscale-engine 1\ninput %s\nidentity %s\nstage %s\nsignature %s\nrecord %zu\ntile_points %llu\n"
                "tile_edge %.17g\npoints %llu\n",
                input.c_str(), memory ? "memory" : fileIdentity(input).c_str(), stage.name().c_str(),
                stage.signature().c_str(), plan.recordBytes, (unsigned long long)plan.tilePoints, plan.grid.edge,
                (unsigned long long)s.points);
  plan.manifest = manifest;
  return plan;
}

std::set<uint64_t> Job::Impl::openWork(const TilePlan& plan, const ScanSummary& s) {
  // A refused --resume throws here, before anything in the folder changed; the destructor
  // removes the scan's copy.
  std::set<uint64_t> done = work.open(plan.manifest, opt.resume, ctx);
  opened = true;
  // A resumed journal is kept whatever happens next: the right --resume still continues.
  if (!done.empty()) keepWork = true;
  if (std::rename(scanPath().c_str(), work.file("points.bin").c_str()) != 0)
    throw IoError(scanPath(), "cannot move the scanned points");
  RawFile results(work.file("results.bin"), O_RDWR | O_CREAT);
  if (done.empty()) results.truncate(0);
  results.truncate(s.points * plan.recordBytes);
  return done;
}

SpilledTiles Job::Impl::spillPoints(const TilePlan& plan, const ScanSummary& s, RunStats& stats, uint64_t begin,
                                    uint64_t end, uint32_t file) const {
  const TileGrid& grid = plan.grid;
  const size_t nTiles = grid.count();
  SpilledTiles tiles;
  tiles.blocks.resize(nTiles);
  tiles.points.assign(nTiles, 0);
  tiles.owned.assign(nTiles, 0);
  if (nTiles == 1 && begin == 0 && end == s.points && file == 0 && !distributed()) {
    tiles.points[0] = tiles.owned[0] = s.points;
    tiles.inScanCopy = true;
    return tiles;
  }
  RawFile spillFile(spillPath(file), O_RDWR | O_CREAT | O_TRUNC);
  RawFile pf(work.file("points.bin"), O_RDONLY);
  // Buffers of all tiles together use about a sixth of the budget.
  const size_t perTile = std::max<size_t>(64, size_t(opt.memoryBytes / 6 / sizeof(SpillRecord) / std::max<size_t>(1, nTiles)));
  std::vector<std::vector<SpillRecord>> buffers(nTiles);
  uint64_t spillEnd = 0;
  auto flush = [&](size_t t) {
    auto& b = buffers[t];
    if (b.empty()) return;
    spillFile.pwriteAll(b.data(), b.size() * sizeof(SpillRecord), spillEnd);
    tiles.blocks[t].push_back({spillEnd, uint32_t(b.size()), file});
    spillEnd += b.size() * sizeof(SpillRecord);
    b.clear();
    b.shrink_to_fit();
  };
  auto push = [&](size_t t, const SpillRecord& rec) {
    if (buffers[t].capacity() == 0) buffers[t].reserve(perTile);
    buffers[t].push_back(rec);
    ++tiles.points[t];
    if (buffers[t].size() >= perTile) flush(t);
  };
  std::vector<unsigned char> buf;
  std::vector<size_t> haloTiles;
  Progress progress(ctx, "tile", end - begin, "points");
  for (uint64_t i = begin; i < end; i += kReadChunk) {
    ctx.checkInterrupt();
    const size_t n = size_t(std::min<uint64_t>(kReadChunk, end - i));
    buf.resize(n * pointBytes());
    pf.preadAll(buf.data(), buf.size(), i * pointBytes());
    for (size_t j = 0; j < n; ++j) {
      SpillRecord r{};
      r.id = i + j;
      std::memcpy(r.xyz, buf.data() + j * pointBytes(), 24);
      if (hasNormals) std::memcpy(r.n, buf.data() + j * pointBytes() + 24, 12);
      const size_t own = grid.tileOf(r.xyz);
      push(own, r);
      ++tiles.owned[own];
      if (plan.halo > 0) {
        grid.haloTiles(r.xyz, plan.halo, haloTiles);
        SpillRecord h = r;
        h.id |= kHaloBit;
        for (size_t t : haloTiles) push(t, h);
        stats.haloPoints += haloTiles.size();
      }
    }
    progress.add(n);
  }
  for (size_t t = 0; t < nTiles; ++t) flush(t);
  progress.finish();
  return tiles;
}

void Job::run(const TileStage& stage) {
  impl_->ctx.run([&] {
    if (impl_->distributed()) runDistributed(stage, *impl_->opt.ranks);
    else runInArena(stage);
  });
}

void Job::runInArena(const TileStage& stage) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  const TilePlan plan = m.planTiles(stage, summary_, 0);
  m.recordBytes = plan.recordBytes;
  stats_.tileEdge = plan.grid.edge;
  const std::set<uint64_t> done = m.openWork(plan, summary_);
  const SpilledTiles spilled = m.spillPoints(plan, summary_, stats_, 0, summary_.points, 0);

  m.keepWork = true;
  stats_.tileSeconds = secondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  m.computeTiles(stage, plan, spilled, done, {}, 0, 1, stats_);
  stats_.computeSeconds = secondsSince(t1);
  ::unlink(m.spillPath(0).c_str());
  m.ran = true;
}

void Job::Impl::computeTiles(const TileStage& stage, const TilePlan& plan, const SpilledTiles& spilled,
                             const std::set<uint64_t>& done, const std::vector<int>& owner, int me,
                             uint32_t spillFiles, RunStats& stats) {
  std::vector<size_t> pending;
  uint64_t myPoints = 0, resumedPoints = 0;
  for (size_t t = 0; t < spilled.count(); ++t) {
    if (spilled.owned[t] == 0) continue;
    ++stats.tiles;
    stats.maxTilePoints = std::max(stats.maxTilePoints, spilled.points[t]);
    const bool finished = done.count(t) != 0;
    if (finished) ++stats.tilesResumed;
    if (!owner.empty() && owner[t] != me) continue;
    myPoints += spilled.owned[t];
    if (finished) resumedPoints += spilled.owned[t];
    else pending.push_back(t);
  }
  std::vector<std::unique_ptr<RawFile>> spill;
  if (!spilled.inScanCopy)
    for (uint32_t r = 0; r < spillFiles; ++r) spill.push_back(std::make_unique<RawFile>(spillPath(r), O_RDONLY));
  std::unique_ptr<const RawFile> scanCopy;
  if (spilled.inScanCopy) scanCopy = std::make_unique<const RawFile>(work.file("points.bin"), O_RDONLY);
  // In a distributed run the ranks write into the one results.bin at their points' rows:
  // disjoint byte ranges, read by rank 0 only after every rank closed the file.
  RawFile results(work.file("results.bin"), O_RDWR);
  Progress progress(ctx, stage.name(), myPoints, "points");
  progress.add(resumedPoints);
  SpilledTileSteps steps(stage, plan, spilled, spill, scanCopy.get(), pointBytes(), results, work, hasNormals,
                         progress, ctx.interrupter());
  PipelineScheduler(tilesInFlight(), ctx.interrupter()).run(pending, steps);
  progress.finish();
  ctx.checkInterrupt();
}

void Job::runDistributed(const TileStage& stage, const Ranks& ranks) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  // Rank 0 plans the tiles, opens the work folder (or resumes it) and gives each rank a
  // compact region of tiles of about equal estimated cost; the others receive all of it. The
  // tiling is the one-process tiling, so a tile's records are the same bits on any rank.
  TilePlan plan;
  std::vector<uint64_t> done;
  m.agree([&] {
    if (!ranks.root()) return;
    plan = m.planTiles(stage, summary_, ranks.size());
    const std::set<uint64_t> journal = m.openWork(plan, summary_);
    done.assign(journal.begin(), journal.end());
  });
  {
    WireWriter w;
    if (ranks.root())
      w.put(plan.halo).put(plan.recordBytes).put(plan.tilePoints).put(plan.grid).put(plan.manifest).put(done).put(plan.owner);
    ranks.broadcast(w.bytes());
    if (!ranks.root()) {
      WireReader r(w.bytes());
      r.get(plan.halo), r.get(plan.recordBytes), r.get(plan.tilePoints), r.get(plan.grid), r.get(plan.manifest);
      r.get(done), r.get(plan.owner);
    }
  }
  m.recordBytes = plan.recordBytes;
  stats_.tileEdge = plan.grid.edge;

  // Pass 2: each rank spills its own slice of the points, in input order, into its own file.
  const uint32_t me = uint32_t(ranks.rank()), P = uint32_t(ranks.size());
  SpilledTiles mine;
  m.agree([&] {
    if (!ranks.root()) m.work.join(ranks.rank());
    const uint64_t n = summary_.points;
    mine = m.spillPoints(plan, summary_, stats_, n * me / P, n * (me + 1) / P, me);
  });
  // Every rank learns where every tile's points are. Rank r's slice precedes rank r+1's, so
  // the blocks in rank order give each tile its points in input order, as in one process.
  SpilledTiles spilled;
  {
    WireWriter w;
    w.put(mine.points).put(mine.owned);
    for (const auto& b : mine.blocks) w.put(b);
    const std::vector<std::string> all = ranks.allGather(w.bytes());
    const size_t nTiles = plan.grid.count();
    spilled.blocks.resize(nTiles);
    spilled.points.assign(nTiles, 0);
    spilled.owned.assign(nTiles, 0);
    for (const std::string& bytes : all) {
      WireReader r(bytes);
      std::vector<uint64_t> points, owned;
      r.get(points), r.get(owned);
      for (size_t t = 0; t < nTiles; ++t) {
        std::vector<Block> blocks;
        r.get(blocks);
        spilled.points[t] += points[t];
        spilled.owned[t] += owned[t];
        spilled.blocks[t].insert(spilled.blocks[t].end(), blocks.begin(), blocks.end());
      }
    }
  }

  // Pass 3: this rank's tiles, from every rank's spill file. After the agreement no rank reads
  // a spill file any more, and every rank has closed results.bin.
  m.keepWork = true;
  stats_.tileSeconds = secondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  m.agree([&] {
    m.computeTiles(stage, plan, spilled, std::set<uint64_t>(done.begin(), done.end()), plan.owner, int(me), P, stats_);
    if (!ranks.root()) m.work.closeJournal();
  });
  stats_.computeSeconds = secondsSince(t1);
  ::unlink(m.spillPath(me).c_str());
  m.ran = true;
}

PlanFigures Job::planOnly(const TileStage& stage, int ranks) {
  return impl_->ctx.run([&] { return impl_->planTiles(stage, summary_, ranks).figures; });
}

bool Job::writesOutput() const { return impl_->root(); }

io::ChunkShare Job::chunkShare() {
  io::ChunkShare share;
  if (!impl_->distributed()) return share;
  Impl& m = *impl_;
  const int ranks = m.opt.ranks->size();
  share.rank = m.opt.ranks->rank();
  share.pointRows = summary_.points;
  // Equal runs of rows: a row costs the same to compress wherever it is. Rank 0 carries the
  // writing of every chunk besides, but that is I/O of bytes already compressed.
  for (int r = 0; r <= ranks; ++r) share.firstRow.push_back(summary_.points * uint64_t(r) / uint64_t(ranks));
  share.shardPath = [this](int rank) { return impl_->work.file("chunks." + std::to_string(rank) + ".bin"); };
  share.awaitShards = [this] { impl_->agree([] {}); };
  return share;
}

void Job::writeShard(const std::function<void()>& write) {
  if (!impl_->distributed() || impl_->root()) throw std::logic_error("engine: writeShard is for the ranks other than 0");
  impl_->agree([&] { impl_->ctx.run(write); });
}

PlanFigures planRun(const RunContext& context, const std::string& input, EngineOptions options, TileStage& stage,
                    int ranks) {
  options.ranks = nullptr;
  options.resume = false;
  // The plan's scan copy goes beside the run's work folder; without one (a library caller's
  // default options), to the temporary folder rather than ".plan" in the current one.
  if (options.workDir.empty())
    options.workDir = (std::filesystem::temp_directory_path() / ("mscale-plan-" + std::to_string(::getpid()))).string();
  options.workDir += ".plan";
  Job job(context, input, std::move(options));
  stage.configure(job.scan());
  return job.planOnly(stage, ranks);
}

void Job::forEachChunk(size_t chunkPoints, const std::function<void(const PointSet&, const unsigned char*)>& fn,
                       std::pair<uint64_t, uint64_t> rows) const {
  // The writer's compression tasks go to the arena that runs them.
  impl_->ctx.run([&] { forEachChunkInArena(chunkPoints, fn, rows); });
}

void Job::forEachChunkInArena(size_t chunkPoints,
                              const std::function<void(const PointSet&, const unsigned char*)>& fn,
                              std::pair<uint64_t, uint64_t> rows) const {
  const Impl& m = *impl_;
  // After run() every rank finds the points in the work folder (rank 0 moved them in).
  RawFile pf(m.opened || m.ran ? m.work.file("points.bin") : m.scanPath(), O_RDONLY);
  std::unique_ptr<RawFile> results;
  if (m.ran) results = std::make_unique<RawFile>(m.work.file("results.bin"), O_RDONLY);
  PointSet chunk;
  std::vector<unsigned char> buf, rec;
  const uint64_t end = std::min(rows.second, summary_.points);
  for (uint64_t i = rows.first; i < end; i += chunkPoints) {
    m.ctx.checkInterrupt();
    const size_t n = size_t(std::min<uint64_t>(chunkPoints, end - i));
    buf.resize(n * m.pointBytes());
    pf.preadAll(buf.data(), buf.size(), i * m.pointBytes());
    chunk.positions.resize(3 * n);
    chunk.ids.resize(n);
    chunk.normals.resize(m.hasNormals ? 3 * n : 0);
    chunk.attributes.resize(m.attributes.size());
    for (size_t a = 0; a < m.attributes.size(); ++a) {
      chunk.attributes[a].name = m.attributes[a].first;
      chunk.attributes[a].type = m.attributes[a].second;
      chunk.attributes[a].values.resize(n);
    }
    // The rows are unpacked on every thread: this loop runs once per pass over the points,
    // between passes that are parallel (each row is its own, so the result is the same).
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t j = range.begin(); j < range.end(); ++j) {
        const unsigned char* r = buf.data() + j * m.pointBytes();
        std::memcpy(&chunk.positions[3 * j], r, 24);
        if (m.hasNormals) std::memcpy(&chunk.normals[3 * j], r + 24, 12);
        const unsigned char* at = r + (m.hasNormals ? 36 : 24);
        for (size_t a = 0; a < m.attributes.size(); ++a) {
          chunk.attributes[a].values[j] = loadScalar(at, m.attributes[a].second, false);
          at += scalarSize(m.attributes[a].second);
        }
        chunk.ids[j] = i + j;
      }
    });
    if (results) {
      rec.resize(n * m.recordBytes);
      results->preadAll(rec.data(), rec.size(), i * m.recordBytes);
    }
    fn(chunk, results ? rec.data() : nullptr);
  }
}

const std::vector<Triangle>& Job::faces() const { return impl_->faces; }

const std::string& Job::workDir() const { return impl_->opt.workDir; }

const RunContext& Job::context() const { return impl_->ctx; }

bool Job::keepsTiles() const { return impl_->opened && impl_->keepWork && !impl_->finished; }

[[noreturn]] void rethrowKeepingTiles(const Job& job, const IoError& e) {
  if (!job.keepsTiles()) throw e;
  throw IoError("", std::string(e.what()) + "; the finished tiles are kept in " + job.workDir() +
                        ": free the space (or lift the limit) and run the same command with --resume to continue");
}

uint64_t tilesInFlight(unsigned threads) { return uint64_t(std::min(threads, kMaxTilesComputing)) + 1; }

uint64_t tilePointsFor(uint64_t memoryBytes, unsigned threads, size_t recordBytes) {
  return std::max<uint64_t>(4096, memoryBytes / 2 / (tilesInFlight(threads) * (kBytesPerTilePoint + recordBytes)));
}

uint64_t parseMemoryBudget(const std::string& text, const std::string& what) {
  const uint64_t bytes = parseByteSize(text, what);
  if (bytes < (64ull << 20)) throw UsageError(what + " must be at least 64M");
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && pageSize > 0 && bytes > uint64_t(pages) * uint64_t(pageSize)) {
    const double gib = double(uint64_t(pages) * uint64_t(pageSize)) / double(1ull << 30);
    char shown[64];
    std::snprintf(shown, sizeof shown, "%.1fG", gib);
    throw UsageError(what + " " + text + " is more than this machine's physical memory (" + shown + "); give at most that");
  }
  return bytes;
}

void Job::finish() {
  Impl& m = *impl_;
  if (m.distributed()) {
    // The end of a distributed run is agreed: the other ranks wait here until rank 0 has
    // committed the output (the output of analyze's normals pass is its next input).
    m.endAgreed = true;
    m.agree([&] {
      if (m.root()) m.work.remove();
      else m.work.closeJournal();
    });
  } else {
    m.work.remove();
  }
  m.finished = true;
}

}  // namespace mscale::engine
