#include "mscale/engine/engine.h"

#include <fcntl.h>
#include <unistd.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <filesystem>
#include <set>
#include <thread>

#include "mscale/core/error.h"
#include "mscale/core/progress.h"
#include "mscale/core/units.h"
#include "mscale/engine/tile_grid.h"
#include "mscale/engine/work_dir.h"
#include "mscale/io/memory_reader.h"
#include "mscale/io/scan_reader.h"
#include "mscale/spatial/spacing.h"

namespace mscale::engine {

unsigned threadCount(unsigned requested) {
  if (requested) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw ? hw : 1;
}

namespace {

constexpr size_t kReadChunk = 1 << 16;

/// A raw file opened for positional reads and writes.
class RawFile {
 public:
  RawFile(const std::string& path, int flags) : path_(path) {
    fd_ = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  ~RawFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  void pwriteAll(const void* p, size_t n, uint64_t off) {
    const char* c = static_cast<const char*>(p);
    while (n) {
      const ssize_t w = ::pwrite(fd_, c, n, off_t(off));
      if (w <= 0) throw IoError(path_, std::string("write failed: ") + std::strerror(errno));
      c += w, n -= size_t(w), off += uint64_t(w);
    }
  }
  void preadAll(void* p, size_t n, uint64_t off) const {
    char* c = static_cast<char*>(p);
    while (n) {
      const ssize_t r = ::pread(fd_, c, n, off_t(off));
      if (r <= 0) throw IoError(path_, "read failed (work file truncated?)");
      c += r, n -= size_t(r), off += uint64_t(r);
    }
  }
  void truncate(uint64_t size) {
    if (::ftruncate(fd_, off_t(size)) != 0) throw IoError(path_, std::string("cannot size: ") + std::strerror(errno));
  }

 private:
  std::string path_;
  int fd_ = -1;
};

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
};

}  // namespace

struct Job::Impl {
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
  /// The scan's copy of the points, beside the work folder until run() has opened it: a
  /// refused --resume must leave the folder exactly as it was.
  std::string scanPath() const { return opt.workDir + ".points.tmp"; }
  std::unique_ptr<tbb::global_control> threads;

  Impl(std::string in, EngineOptions o)
      : input(std::move(in)), opt(std::move(o)), work(opt.workDir) {
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threadCount(opt.threads));
  }
  /// The input's per-point attributes ride in the work copy of the points, in their own types,
  /// after the position and normal, so that forEachChunk hands them to the writer in input order.
  std::vector<std::pair<std::string, ScalarType>> attributes;
  size_t attributeBytes = 0;
  std::vector<Triangle> faces;
  size_t pointBytes() const { return (hasNormals ? 36 : 24) + attributeBytes; }
};

Job::Job(std::string input, EngineOptions options) : impl_(new Impl(std::move(input), std::move(options))) {
  if (impl_->opt.workDir.empty()) throw UsageError("engine: no work folder given");
}

Job::Job(const PointSet& points, std::string name, EngineOptions options) : Job(std::move(name), std::move(options)) {
  if (impl_->opt.resume) throw UsageError(impl_->input + ": a run over points in memory cannot be resumed");
  impl_->memory = &points;
}

Job::~Job() {
  // A run that failed before computing anything leaves nothing to resume: clean up. One that
  // failed later keeps its journal for --resume (a SIGKILL skips this, harmlessly).
  // A refused --resume never opened the folder: it stays as it was, for the right --resume.
  ::unlink(impl_->scanPath().c_str());
  if (!impl_->finished && impl_->opened && !impl_->keepWork) impl_->work.remove();
}

static double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const ScanSummary& Job::scan() {
  const auto t0 = std::chrono::steady_clock::now();
  // The work folder is opened (and, without --resume, emptied) by run(); the scan writes its
  // copy of the points beside it first, so that it touches nothing a --resume needs.
  auto reader = impl_->memory ? io::readMemory(*impl_->memory, impl_->input) : io::openScan(impl_->input);
  summary_.input = impl_->input;
  summary_.header = reader->header();
  impl_->hasNormals = summary_.header.hasNormals;
  impl_->attributes = summary_.header.attributes;
  impl_->attributeBytes = 0;
  for (const auto& a : impl_->attributes) impl_->attributeBytes += scalarSize(a.second);
  const std::string pointsPath = impl_->scanPath();
  FILE* out = std::fopen(pointsPath.c_str(), "wb");
  if (!out) throw IoError(pointsPath, std::string("cannot create: ") + std::strerror(errno));
  // Closed explicitly below, where its result is checked; this only closes it on a throw.
  std::unique_ptr<FILE, int (*)(FILE*)> guard(out, std::fclose);
  PointSet chunk;
  spatial::SpacingSampler sampler;
  Progress progress("scan " + impl_->input, summary_.header.recordsKnown ? summary_.header.records : 0, "points",
                    impl_->opt.quiet);
  std::vector<unsigned char> buf;
  while (size_t n = reader->read(chunk, kReadChunk)) {
    checkInterrupt();
    summary_.bounds.extend(chunk.bounds());
    sampler.add(chunk.positions.data(), n);
    buf.resize(n * impl_->pointBytes());
    for (size_t i = 0; i < n; ++i) {
      unsigned char* r = buf.data() + i * impl_->pointBytes();
      std::memcpy(r, chunk.position(i), 24);
      if (impl_->hasNormals) std::memcpy(r + 24, chunk.normal(i), 12);
      unsigned char* at = r + (impl_->hasNormals ? 36 : 24);
      for (size_t a = 0; a < impl_->attributes.size(); ++a) {
        storeScalar(at, impl_->attributes[a].second, chunk.attributes[a].values[i]);
        at += scalarSize(impl_->attributes[a].second);
      }
    }
    if (std::fwrite(buf.data(), 1, buf.size(), out) != buf.size())
      throw IoError(pointsPath, std::string("write failed: ") + std::strerror(errno));
    summary_.points += n;
    progress.add(n);
  }
  progress.finish();
  if (std::fflush(out) != 0) throw IoError(pointsPath, std::string("write failed: ") + std::strerror(errno));
  if (std::fclose(guard.release()) != 0) throw IoError(pointsPath, std::string("write failed: ") + std::strerror(errno));
  // The rest of the file (faces, other elements) is read too: a broken tail must fail the
  // run, not slip through into an output that looks complete.
  impl_->faces = reader->readFaces();
  summary_.faces = impl_->faces.size();
  summary_.nanDropped = reader->nanDropped();
  if (summary_.points == 0) throw InputError(impl_->input, "no points");
  summary_.spacing = sampler.spacing();
  if (!(summary_.spacing > 0)) summary_.spacing = summary_.bounds.diagonal() / std::max<double>(1, std::sqrt(double(summary_.points)));
  if (!(summary_.spacing > 0)) summary_.spacing = 1;  // all points coincide
  stats_.scanSeconds = secondsSince(t0);
  return summary_;
}

void Job::run(const TileStage& stage) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  const StageNeeds needs = stage.needs();
  if (needs.kind == StageNeeds::Kind::WholeObject)
    throw UsageError("stage '" + stage.name() + "' needs the whole object at once and cannot be streamed in tiles");
  const double halo = needs.kind == StageNeeds::Kind::Pointwise ? 0.0 : needs.supportRadius;
  if (!(halo >= 0) || !std::isfinite(halo)) throw UsageError("stage '" + stage.name() + "': invalid support radius");
  m.recordBytes = stage.recordBytes();
  const unsigned nThreads = threadCount(m.opt.threads);
  const uint64_t tokens = nThreads + 1;

  // Tile size: owned points per tile from the memory budget (about half of it for tiles in
  // flight, the rest for spill buffers and the writer), unless given.
  uint64_t tilePoints = m.opt.tilePoints;
  if (!tilePoints)
    tilePoints = std::max<uint64_t>(4096, m.opt.memoryBytes / 2 / (tokens * (kBytesPerTilePoint + m.recordBytes)));

  // Occupancy at fine resolution decides the tile edge (power-of-two multiple of a fine cell).
  const std::string pointsScan = m.scanPath();
  OccupancyCounter occ(summary_.bounds);
  {
    RawFile pf(pointsScan, O_RDONLY);
    std::vector<unsigned char> buf;
    for (uint64_t i = 0; i < summary_.points; i += kReadChunk) {
      const size_t n = size_t(std::min<uint64_t>(kReadChunk, summary_.points - i));
      buf.resize(n * m.pointBytes());
      pf.preadAll(buf.data(), buf.size(), i * m.pointBytes());
      for (size_t j = 0; j < n; ++j) {
        double p[3];
        std::memcpy(p, buf.data() + j * m.pointBytes(), 24);
        occ.add(p);
      }
    }
  }
  const int minCells = int(std::ceil(halo / occ.cellSize()));
  const int cells = occ.chooseTileCells(tilePoints, std::max(1, minCells));
  const TileGrid grid = TileGrid::cover(summary_.bounds, occ.origin(), occ.cellSize() * cells);
  stats_.tileEdge = grid.edge;

  // The manifest: everything the records depend on. Tiling is included because the journal
  // names tiles by index.
  char manifest[1024];
  std::snprintf(manifest, sizeof manifest,
                "mscale-engine 1\ninput %s\nidentity %s\nstage %s\nsignature %s\nrecord %zu\ntile_points %llu\n"
                "tile_edge %.17g\npoints %llu\n",
                m.input.c_str(), m.memory ? "memory" : fileIdentity(m.input).c_str(), stage.name().c_str(), stage.signature().c_str(),
                m.recordBytes, (unsigned long long)tilePoints, grid.edge, (unsigned long long)summary_.points);
  // A refused --resume throws here, before anything in the folder changed; the destructor
  // removes the scan's copy.
  const std::set<uint64_t> done = m.work.open(manifest, m.opt.resume, m.opt.quiet);
  m.opened = true;
  // A resumed journal is kept whatever happens next: the right --resume still continues.
  if (!done.empty()) m.keepWork = true;
  if (std::rename(pointsScan.c_str(), m.work.file("points.bin").c_str()) != 0)
    throw IoError(pointsScan, "cannot move the scanned points");

  RawFile results(m.work.file("results.bin"), O_RDWR | O_CREAT);
  if (done.empty()) results.truncate(0);
  results.truncate(summary_.points * m.recordBytes);

  // Pass 2: spill every point into its own tile and into the halos of tiles within reach.
  const size_t nTiles = grid.count();
  std::vector<std::vector<Block>> blocks(nTiles);
  std::vector<uint64_t> tileCount(nTiles, 0), ownedCount(nTiles, 0);
  {
    RawFile spill(m.work.file("spill.bin"), O_RDWR | O_CREAT | O_TRUNC);
    RawFile pf(m.work.file("points.bin"), O_RDONLY);
    // Buffers of all tiles together use about a sixth of the budget.
    const size_t perTile = std::max<size_t>(64, size_t(m.opt.memoryBytes / 6 / sizeof(SpillRecord) / std::max<size_t>(1, nTiles)));
    std::vector<std::vector<SpillRecord>> buffers(nTiles);
    uint64_t spillEnd = 0;
    auto flush = [&](size_t t) {
      auto& b = buffers[t];
      if (b.empty()) return;
      spill.pwriteAll(b.data(), b.size() * sizeof(SpillRecord), spillEnd);
      blocks[t].push_back({spillEnd, uint32_t(b.size())});
      spillEnd += b.size() * sizeof(SpillRecord);
      b.clear();
      b.shrink_to_fit();
    };
    std::vector<unsigned char> buf;
    std::vector<size_t> haloTiles;
    Progress progress("tile", summary_.points, "points", m.opt.quiet);
    for (uint64_t i = 0; i < summary_.points; i += kReadChunk) {
      checkInterrupt();
      const size_t n = size_t(std::min<uint64_t>(kReadChunk, summary_.points - i));
      buf.resize(n * m.pointBytes());
      pf.preadAll(buf.data(), buf.size(), i * m.pointBytes());
      for (size_t j = 0; j < n; ++j) {
        SpillRecord r{};
        r.id = i + j;
        std::memcpy(r.xyz, buf.data() + j * m.pointBytes(), 24);
        if (m.hasNormals) std::memcpy(r.n, buf.data() + j * m.pointBytes() + 24, 12);
        const size_t own = grid.tileOf(r.xyz);
        auto push = [&](size_t t, const SpillRecord& rec) {
          if (buffers[t].capacity() == 0) buffers[t].reserve(perTile);
          buffers[t].push_back(rec);
          ++tileCount[t];
          if (buffers[t].size() >= perTile) flush(t);
        };
        push(own, r);
        ++ownedCount[own];
        if (halo > 0) {
          grid.haloTiles(r.xyz, halo, haloTiles);
          SpillRecord h = r;
          h.id |= kHaloBit;
          for (size_t t : haloTiles) push(t, h);
          stats_.haloPoints += haloTiles.size();
        }
      }
      progress.add(n);
    }
    for (size_t t = 0; t < nTiles; ++t) flush(t);
    progress.finish();
  }

  // Pass 3: tiles through a pipeline: serial load -> parallel compute -> serial write. At
  // most `tokens` tiles are alive at once, which bounds memory by construction.
  std::vector<size_t> pending;
  for (size_t t = 0; t < nTiles; ++t) {
    if (ownedCount[t] == 0) continue;
    ++stats_.tiles;
    stats_.maxTilePoints = std::max(stats_.maxTilePoints, tileCount[t]);
    if (done.count(t)) ++stats_.tilesResumed;
    else pending.push_back(t);
  }
  struct TileJob {
    size_t slot;  // index in `inFlight`
    size_t tile;
    PointSet points;
    size_t owned = 0;
    std::vector<unsigned char> records;
  };
  // The jobs between the first and the last filter are owned here, not by the pipeline: when a
  // signal or an error cancels it, TBB drops the items in flight, and they must still be freed
  // (LeakSanitizer found each interrupted run leaving a tile's points and records behind).
  std::vector<std::unique_ptr<TileJob>> inFlight(pending.size());
  RawFile spill(m.work.file("spill.bin"), O_RDONLY);
  m.keepWork = true;
  stats_.tileSeconds = secondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  Progress progress(stage.name(), summary_.points, "points", m.opt.quiet);
  uint64_t resumedPoints = 0;
  for (size_t t = 0; t < nTiles; ++t)
    if (done.count(t)) resumedPoints += ownedCount[t];
  progress.add(resumedPoints);
  size_t next = 0;
  WorkDir& work = m.work;
  const size_t recBytes = m.recordBytes;
  const bool withNormals = m.hasNormals;
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, TileJob*>(tbb::filter_mode::serial_in_order,
                                       [&](tbb::flow_control& fc) -> TileJob* {
                                         if (next >= pending.size() || interruptRequested()) {
                                           fc.stop();
                                           return nullptr;
                                         }
                                         inFlight[next] = std::make_unique<TileJob>();
                                         TileJob* job = inFlight[next].get();
                                         job->slot = next;
                                         job->tile = pending[next++];
                                         std::vector<SpillRecord> recs(tileCount[job->tile]);
                                         size_t at = 0;
                                         for (const Block& b : blocks[job->tile]) {
                                           spill.preadAll(&recs[at], b.count * sizeof(SpillRecord), b.offset);
                                           at += b.count;
                                         }
                                         // Owned points first, then the halo; each part in Morton order of
                                         // its position in the tile box so that queries walk the tree
                                         // coherently. Order never changes a record: neighbours are always
                                         // sorted by (distance, id).
                                         const double lo[3] = {grid.origin[0], grid.origin[1], grid.origin[2]};
                                         auto morton = [&](const SpillRecord& r) {
                                           uint64_t code = 0;
                                           uint32_t c[3];
                                           for (int k = 0; k < 3; ++k) {
                                             const double f = std::floor((r.xyz[k] - lo[k]) / grid.edge);
                                             const double u = (r.xyz[k] - lo[k]) / grid.edge - f;
                                             c[k] = uint32_t(std::clamp(u, 0.0, 1.0) * 2097151.0);
                                           }
                                           for (int b = 20; b >= 0; --b)
                                             for (int k = 0; k < 3; ++k) code = (code << 1) | ((c[k] >> b) & 1u);
                                           return code;
                                         };
                                         std::vector<std::pair<uint64_t, uint32_t>> keys(recs.size());
                                         for (size_t i = 0; i < recs.size(); ++i)
                                           keys[i] = {(recs[i].id & kHaloBit) | (morton(recs[i]) >> 1), uint32_t(i)};
                                         std::sort(keys.begin(), keys.end());
                                         {
                                           std::vector<SpillRecord> sorted(recs.size());
                                           for (size_t i = 0; i < keys.size(); ++i) sorted[i] = recs[keys[i].second];
                                           recs.swap(sorted);
                                         }
                                         PointSet& p = job->points;
                                         p.positions.resize(3 * recs.size());
                                         p.ids.resize(recs.size());
                                         if (withNormals) p.normals.resize(3 * recs.size());
                                         for (size_t i = 0; i < recs.size(); ++i) {
                                           if (!(recs[i].id & kHaloBit)) job->owned = i + 1;
                                           p.ids[i] = recs[i].id & ~kHaloBit;
                                           std::memcpy(&p.positions[3 * i], recs[i].xyz, 24);
                                           if (withNormals) std::memcpy(&p.normals[3 * i], recs[i].n, 12);
                                         }
                                         return job;
                                       }) &
          tbb::make_filter<TileJob*, TileJob*>(tbb::filter_mode::parallel,
                                               [&](TileJob* job) -> TileJob* {
                                                 spatial::KdTree tree(job->points.positions.data(), job->points.ids.data(),
                                                                      job->points.size());
                                                 TileView view{job->points, job->owned, tree};
                                                 const auto context = stage.prepareTile(view);
                                                 view.context = context.get();
                                                 job->records.resize(job->owned * recBytes);
                                                 // Each point's record depends only on its neighbours, so the
                                                 // split into ranges cannot change any bit.
                                                 tbb::parallel_for(tbb::blocked_range<size_t>(0, job->owned, 256),
                                                                   [&](const tbb::blocked_range<size_t>& r) {
                                                                     // A signal stops a tile within one range (256
                                                                     // points at most): the unfinished tile is not
                                                                     // journaled, so --resume recomputes it.
                                                                     checkInterrupt();
                                                                     stage.computeRange(view, r.begin(), r.end(),
                                                                                        job->records.data() + r.begin() * recBytes);
                                                                   });
                                                 return job;
                                               }) &
          tbb::make_filter<TileJob*, void>(tbb::filter_mode::serial_in_order, [&](TileJob* job) {
            const std::unique_ptr<TileJob> own = std::move(inFlight[job->slot]);
            // Records by id, then runs of consecutive ids with one pwrite each.
            const auto& ids = job->points.ids;
            std::vector<uint32_t> byId(job->owned);
            std::iota(byId.begin(), byId.end(), 0u);
            std::sort(byId.begin(), byId.end(), [&](uint32_t a, uint32_t b) { return ids[a] < ids[b]; });
            std::vector<unsigned char> run;
            for (size_t a = 0; a < job->owned;) {
              size_t b = a + 1;
              while (b < job->owned && ids[byId[b]] == ids[byId[b - 1]] + 1) ++b;
              run.resize((b - a) * recBytes);
              for (size_t i = a; i < b; ++i)
                std::memcpy(&run[(i - a) * recBytes], job->records.data() + size_t(byId[i]) * recBytes, recBytes);
              results.pwriteAll(run.data(), run.size(), ids[byId[a]] * recBytes);
              a = b;
            }
            work.markDone(job->tile);
            progress.add(job->owned);
          }));
  progress.finish();
  checkInterrupt();
  stats_.computeSeconds = secondsSince(t1);
  ::unlink(m.work.file("spill.bin").c_str());
  m.ran = true;
}

void Job::forEachChunk(size_t chunkPoints,
                       const std::function<void(const PointSet&, const unsigned char*)>& fn) const {
  const Impl& m = *impl_;
  RawFile pf(m.opened ? m.work.file("points.bin") : m.scanPath(), O_RDONLY);
  std::unique_ptr<RawFile> results;
  if (m.ran) results = std::make_unique<RawFile>(m.work.file("results.bin"), O_RDONLY);
  PointSet chunk;
  std::vector<unsigned char> buf, rec;
  for (uint64_t i = 0; i < summary_.points; i += chunkPoints) {
    checkInterrupt();
    const size_t n = size_t(std::min<uint64_t>(chunkPoints, summary_.points - i));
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
    for (size_t j = 0; j < n; ++j) {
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
    if (results) {
      rec.resize(n * m.recordBytes);
      results->preadAll(rec.data(), rec.size(), i * m.recordBytes);
    }
    fn(chunk, results ? rec.data() : nullptr);
  }
}

const std::vector<Triangle>& Job::faces() const { return impl_->faces; }

const std::string& Job::workDir() const { return impl_->opt.workDir; }

bool Job::keepsTiles() const { return impl_->opened && impl_->keepWork && !impl_->finished; }

[[noreturn]] void rethrowKeepingTiles(const Job& job, const IoError& e) {
  if (!job.keepsTiles()) throw e;
  throw IoError("", std::string(e.what()) + "; the finished tiles are kept in " + job.workDir() +
                        ": free the space (or lift the limit) and run the same command with --resume to continue");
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
  impl_->work.remove();
  impl_->finished = true;
}

}  // namespace mscale::engine
