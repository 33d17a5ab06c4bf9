#include "mscale/io/hdf5_store.h"

#include <fcntl.h>
#include <hdf5.h>
#include <tbb/task_group.h>
#include <unistd.h>
#include <libdeflate.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "mscale/core/error.h"
#include "mscale/core/raw_file.h"
#include "mscale/core/signal_cleanup.h"

namespace mscale::io {

H5Type h5TypeOf(ScalarType t) {
  switch (t) {
    case ScalarType::Int8: return H5Type::Int8;
    case ScalarType::UInt8: return H5Type::UInt8;
    case ScalarType::Int16: return H5Type::Int16;
    case ScalarType::UInt16: return H5Type::UInt16;
    case ScalarType::Int32: return H5Type::Int32;
    case ScalarType::UInt32: return H5Type::UInt32;
    case ScalarType::Int64: return H5Type::Int64;
    case ScalarType::UInt64: return H5Type::UInt64;
    case ScalarType::Float32: return H5Type::Float32;
    case ScalarType::Float64: return H5Type::Float64;
  }
  return H5Type::Float64;
}

ScalarType scalarTypeOf(H5Type t) {
  switch (t) {
    case H5Type::Int8: return ScalarType::Int8;
    case H5Type::UInt8: return ScalarType::UInt8;
    case H5Type::Int16: return ScalarType::Int16;
    case H5Type::UInt16: return ScalarType::UInt16;
    case H5Type::Int32: return ScalarType::Int32;
    case H5Type::UInt32: return ScalarType::UInt32;
    case H5Type::Int64: return ScalarType::Int64;
    case H5Type::UInt64: return ScalarType::UInt64;
    case H5Type::Float32: return ScalarType::Float32;
    case H5Type::Float64: return ScalarType::Float64;
  }
  return ScalarType::Float64;
}

namespace {

hid_t fileType(H5Type t) {
  switch (t) {
    case H5Type::Float64: return H5T_IEEE_F64LE;
    case H5Type::Float32: return H5T_IEEE_F32LE;
    case H5Type::UInt8: return H5T_STD_U8LE;
    case H5Type::Int64: return H5T_STD_I64LE;
    case H5Type::UInt64: return H5T_STD_U64LE;
    case H5Type::Int8: return H5T_STD_I8LE;
    case H5Type::Int16: return H5T_STD_I16LE;
    case H5Type::UInt16: return H5T_STD_U16LE;
    case H5Type::Int32: return H5T_STD_I32LE;
    case H5Type::UInt32: return H5T_STD_U32LE;
  }
  return H5T_IEEE_F64LE;
}

/// Around each of mscale's own HDF5 calls: HDF5 prints its error stack by default and mscale
/// reports errors itself, but the printing state is the embedding program's (h5py's, say) and
/// is restored as it was. Debian's libhdf5 is not thread-safe: mscale makes its HDF5 calls
/// from one thread at a time (the engine's single writer; Python's CallLock), so the state
/// saved here is not changed by another thread of mscale's meanwhile. Guards nest.
///
/// The first guard also declines HDF5's exit handler, which works only before HDF5's first
/// call in the process: after a write failed (disk full, a file size limit) H5Fclose fails and
/// leaves the file open, and that handler then crashed closing it again at exit (SIGSEGV
/// instead of exit 1). The output is unlinked anyway; every file mscale keeps was closed and
/// checked explicitly (StoreWriter::commit). A program that called HDF5 first keeps its handler.
class QuietHdf5 {
 public:
  QuietHdf5() {
    static const bool declined = H5dont_atexit() >= 0;
    (void)declined;
    saved_ = H5Eget_auto2(H5E_DEFAULT, &func_, &data_) >= 0;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() {
    if (saved_) H5Eset_auto2(H5E_DEFAULT, func_, data_);
  }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
  bool saved_ = false;
};

void ensureGroups(hid_t file, const std::string& name) {
  for (size_t p = name.find('/', 1); p != std::string::npos; p = name.find('/', p + 1)) {
    const std::string g = name.substr(0, p);
    if (H5Lexists(file, g.c_str(), H5P_DEFAULT) > 0) continue;
    hid_t id = H5Gcreate2(file, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (id < 0) throw IoError("", "cannot create HDF5 group " + g);
    H5Gclose(id);
  }
}

/// Variable-length UTF-8: h5py returns str (not bytes) only for variable-length strings, and
/// h5dump prints non-ASCII text ("§") only when the character set says UTF-8.
void writeStringAttr(hid_t obj, const std::string& name, const std::string& value, const std::string& file) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* text = value.c_str();
  const herr_t r = a < 0 ? -1 : H5Awrite(a, type, &text);
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  if (r < 0) throw IoError(file, "cannot write HDF5 attribute " + name);
}

template <class T>
void writeScalarAttr(hid_t obj, const std::string& name, hid_t ftype, hid_t mtype, T v, const std::string& file) {
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  hid_t a = H5Acreate2(obj, name.c_str(), ftype, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t r = a < 0 ? -1 : H5Awrite(a, mtype, &v);
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  if (r < 0) throw IoError(file, "cannot write HDF5 attribute " + name);
}

/// What the system said about the failed HDF5 call (its drivers keep errno), e.g. "File too
/// large" under a file size limit, "No space left on device".
std::string systemReason() { return errno ? std::strerror(errno) : "I/O error (disk full?)"; }

size_t typeSize(H5Type t) { return scalarSize(scalarTypeOf(t)); }

/// Byte shuffle of `n` elements of E bytes: byte b of element i goes to plane b (HDF5's shuffle
/// filter). A constant E lets the compiler keep each element in registers.
template <size_t E>
void shuffleBytes(const unsigned char* in, size_t n, unsigned char* out) {
  for (size_t i = 0; i < n; ++i)
    for (size_t b = 0; b < E; ++b) out[b * n + i] = in[i * E + b];
}

/// The bytes of each of a byte plane's three probes, which decide whether the plane is worth
/// deflating, and the share of them a deflated probe must stay under.
constexpr size_t kPlaneProbe = 5461;
constexpr double kWorthDeflating = 0.99;

/// Appends `n` bytes as stored (uncompressed) deflate blocks of at most 65,535 bytes (RFC 1951
/// §3.2.4): a byte-aligned 3-bit header padded to a byte, LEN, its complement NLEN, the bytes.
void appendStoredBlocks(const unsigned char* in, size_t n, bool last, std::vector<unsigned char>& out) {
  do {
    const size_t len = std::min<size_t>(n, 65535);
    n -= len;
    const unsigned char header[5] = {uint8_t(last && n == 0 ? 1 : 0), uint8_t(len), uint8_t(len >> 8),
                                     uint8_t(~len), uint8_t(~len >> 8)};
    out.insert(out.end(), header, header + 5);
    out.insert(out.end(), in, in + len);
    in += len;
  } while (n > 0);
}

/// The HDF5 filter pipeline of every chunked dataset, done by hand: byte shuffle, then
/// deflate level 1 as a zlib stream, which is what H5Pset_shuffle + H5Pset_deflate(1) store and
/// what every HDF5 reader decodes. libdeflate writes the stream about twice as fast as zlib's
/// compress2; one compressor per thread.
///
/// After the shuffle, the low-order byte planes of floating-point data are noise: deflate
/// spends most of the store's write on them (about 130 MB/s) and gains nothing (an analyze
/// store's eta, displacement, tau and variation, a position's six low bytes). So the leading
/// planes whose probes (three of 5 kB) do not deflate below 99% go into the stream as stored blocks, and
/// libdeflate compresses the rest as the stream's last part (its final block ends the stream;
/// the Adler-32 is of all the bytes). The stream is a valid zlib stream of the same bytes:
/// readers see the same values. A chunk whose first plane deflates keeps libdeflate's whole
/// stream, byte for byte as before. The 1M-point analyze demo: its write phase 4.6 -> 2.2 s on
/// 2 threads, its store 0.14% larger (gls/tau 1.3%: a plane whose probes look like noise
/// deflates by 4% as a whole); docs/performance.md.
/// Returns false if the compressor could not be made or the stream did not fit.
bool shuffleDeflate(const unsigned char* in, size_t bytes, size_t elemSize, std::vector<unsigned char>& out) {
  thread_local std::vector<unsigned char> shuffled;
  shuffled.resize(bytes);
  const size_t n = bytes / elemSize;
  switch (elemSize) {
    case 1: std::memcpy(shuffled.data(), in, bytes); break;
    case 2: shuffleBytes<2>(in, n, shuffled.data()); break;
    case 4: shuffleBytes<4>(in, n, shuffled.data()); break;
    case 8: shuffleBytes<8>(in, n, shuffled.data()); break;
    default:
      for (size_t i = 0; i < n; ++i)
        for (size_t b = 0; b < elemSize; ++b) shuffled[b * n + i] = in[i * elemSize + b];
  }
  struct Compressor {
    libdeflate_compressor* c = libdeflate_alloc_compressor(1);
    ~Compressor() { libdeflate_free_compressor(c); }
  };
  thread_local Compressor z;
  if (!z.c) return false;
  // A plane is noise when none of three probes (its start, middle and end: an edge chunk's
  // padding of zeros is at the end) deflates below 99%.
  auto isNoise = [&](const unsigned char* plane) {
    thread_local std::vector<unsigned char> room(kPlaneProbe);
    const size_t probe = std::min(n, kPlaneProbe);
    for (const size_t at : {size_t(0), (n - probe) / 2, n - probe})
      // libdeflate returns 0 when the output does not fit in the room it is given.
      if (libdeflate_deflate_compress(z.c, plane + at, probe, room.data(), size_t(kWorthDeflating * double(probe))) != 0)
        return false;
    return true;
  };
  size_t noisePlanes = 0;
  if (elemSize > 1)
    while (noisePlanes < elemSize && isNoise(shuffled.data() + noisePlanes * n)) ++noisePlanes;
  if (noisePlanes == 0) {
    out.resize(libdeflate_zlib_compress_bound(z.c, bytes));
    const size_t len = libdeflate_zlib_compress(z.c, shuffled.data(), bytes, out.data(), out.size());
    out.resize(len);
    return len != 0;
  }
  const size_t stored = noisePlanes * n, rest = bytes - stored;
  out.clear();
  out.reserve(2 + stored + 5 * (stored / 65535 + 1) + libdeflate_deflate_compress_bound(z.c, rest) + 4);
  out.push_back(0x78), out.push_back(0x01);  // zlib header: deflate, 32 kB window, fastest level
  appendStoredBlocks(shuffled.data(), stored, rest == 0, out);
  if (rest > 0) {
    const size_t at = out.size();
    out.resize(at + libdeflate_deflate_compress_bound(z.c, rest));
    const size_t len = libdeflate_deflate_compress(z.c, shuffled.data() + stored, rest, out.data() + at, out.size() - at);
    if (len == 0) return false;
    out.resize(at + len);
  }
  const uint32_t adler = libdeflate_adler32(1, shuffled.data(), bytes);
  const unsigned char trailer[4] = {uint8_t(adler >> 24), uint8_t(adler >> 16), uint8_t(adler >> 8), uint8_t(adler)};
  out.insert(out.end(), trailer, trailer + 4);
  return true;
}

/// One chunk on its way to the file: compressed by whichever thread claims it first (a worker
/// task, or the writer thread while it would otherwise wait), written by the writer thread in
/// chunk order (so that the file's layout, hence its bytes, is the same whatever the thread
/// timing). Shared between the queue and its task, which may run after the chunk is written.
struct CompressedChunk {
  hid_t dataset;
  const std::string* name = nullptr;  // for a shard's index
  hsize_t index = 0;                  // the chunk's index along rows
  hsize_t offset[3] = {0, 0, 0};
  std::vector<unsigned char> rows;  // the chunk's bytes as they came, released once compressed
  size_t elemSize = 1;
  std::vector<unsigned char> bytes;
  bool failed = false;

  enum State : int { kQueued, kClaimed, kDone };
  std::atomic<int> state{kQueued};

  /// Compresses the chunk unless another thread has claimed it; true if this call did. Never
  /// throws: a failure (std::bad_alloc) marks the chunk failed, and the chunk is done either
  /// way, so that the writer waiting for it stops waiting.
  bool compressUnlessClaimed() noexcept {
    int expected = kQueued;
    if (!state.compare_exchange_strong(expected, kClaimed, std::memory_order_acq_rel)) return false;
    try {
      failed = !shuffleDeflate(rows.data(), rows.size(), elemSize, bytes);
    } catch (...) {
      failed = true;
    }
    std::vector<unsigned char>().swap(rows);
    state.store(kDone, std::memory_order_release);
    return true;
  }
  bool done() const { return state.load(std::memory_order_acquire) == kDone; }
};

/// Chunks of about 1 MiB along rows, whole along the other dimensions.
hsize_t chunkRowsFor(hsize_t rows, size_t rowBytes) {
  return std::max<hsize_t>(1, std::min<hsize_t>(rows, (1u << 20) / std::max<size_t>(1, rowBytes)));
}

hsize_t roundUp(hsize_t v, hsize_t step) { return (v + step - 1) / step * step; }

}  // namespace

struct StoreWriter::Impl {
  std::string path, temp;
  hid_t file = -1;
  struct Dataset {
    hid_t id;
    H5Type type;
    std::vector<hsize_t> dims;
    hsize_t chunkRows = 0;
    size_t rowBytes = 0;
    hsize_t nextRow = 0;                 // rows must arrive in order
    hsize_t endRow = 0;                  // rows from here on are another rank's (a shard's)
    bool shared = false;                 // one row per point: its chunks are shared by the ranks
    std::vector<unsigned char> pending;  // the chunk being filled
    const std::string* name = nullptr;
  };
  std::map<std::string, Dataset> datasets;
  ChunkShare share;
  bool sharded() const { return share.ranks() > 1; }
  bool shardOnly() const { return sharded() && share.rank != 0; }
  // A rank other than 0: its compressed chunks, appended, and their index.
  std::unique_ptr<RawFile> shard;
  uint64_t shardBytes = 0;
  std::string shardIndex;
  // Rank 0: where the other ranks' chunks are, once they are written.
  struct Remote {
    int rank;
    uint64_t offset, bytes;
  };
  std::map<std::pair<std::string, uint64_t>, Remote> remote;
  std::vector<std::unique_ptr<RawFile>> shards;
  uint64_t pointCount = 0;
  bool committed = false;
  int cleanup = -1;  // registerTempPath handle of `temp`
  // Compression runs in worker tasks; at most kInFlight chunks wait, which bounds memory.
  static constexpr size_t kInFlight = 8;
  tbb::task_group tasks;
  std::deque<std::shared_ptr<CompressedChunk>> queue;

  hid_t object(const std::string& name) {
    if (name.empty() || name == "/") return file;
    auto it = datasets.find(name);
    if (it != datasets.end()) return it->second.id;
    throw IoError(temp, "no such dataset " + name);
  }

  void submit(Dataset& d, hsize_t chunkIndex) {
    auto c = std::make_shared<CompressedChunk>();
    c->dataset = d.id;
    c->name = d.name;
    c->index = chunkIndex;
    c->offset[0] = chunkIndex * d.chunkRows;
    c->rows = std::move(d.pending);
    c->elemSize = typeSize(d.type);
    d.pending.clear();
    queue.push_back(c);
    tasks.run([c] { c->compressUnlessClaimed(); });
    drain(kInFlight);
  }

  /// Writes finished chunks from the front of the queue until at most `keep` remain. Rather
  /// than wait for the front, the writer thread compresses the oldest chunk no thread has
  /// claimed (with one thread, that is where every chunk compresses); it waits only while the
  /// front is being compressed by another thread and every other chunk is claimed too. Waiting
  /// on the whole task group instead left a core idle while the last chunks of each batch
  /// compressed and while the batch was written.
  void drain(size_t keep) {
    while (!queue.empty()) {
      CompressedChunk& c = *queue.front();
      if (!c.done()) {
        if (queue.size() <= keep) return;
        bool helped = false;
        for (const auto& q : queue)
          if ((helped = q->compressUnlessClaimed())) break;
        if (!helped)
          while (!c.done()) std::this_thread::yield();
        continue;
      }
      if (c.failed) throw IoError(path, "compression failed");
      if (shard) {
        shard->pwriteAll(c.bytes.data(), c.bytes.size(), shardBytes);
        // The name goes by its length: an attribute's name may hold spaces.
        shardIndex += std::to_string(c.name->size()) + " " + *c.name + " " + std::to_string(c.index) + " " +
                      std::to_string(shardBytes) + " " + std::to_string(c.bytes.size()) + "\n";
        shardBytes += c.bytes.size();
      } else {
        errno = 0;
        if (H5Dwrite_chunk(c.dataset, H5P_DEFAULT, 0, c.offset, c.bytes.size(), c.bytes.data()) < 0)
          throw IoError(path, "cannot write to the HDF5 output " + temp + ": " + systemReason());
      }
      // Its task may not run before commit (one thread: no worker takes it) and keeps the
      // chunk alive until then: the bytes go now, so that only kInFlight chunks hold any.
      std::vector<unsigned char>().swap(c.bytes);
      queue.pop_front();
    }
  }

  /// Rank 0, once at commit: waits for every rank's shard and reads their indexes.
  void awaitShards() {
    share.awaitShards();
    shards.resize(size_t(share.ranks()));
    for (int r = 1; r < share.ranks(); ++r) {
      const std::string file = share.shardPath(r);
      shards[size_t(r)] = std::make_unique<RawFile>(file, O_RDONLY);
      std::ifstream in(file + ".index");
      if (!in) throw IoError(file + ".index", "cannot read the index of rank " + std::to_string(r) + "'s chunks");
      size_t length;
      uint64_t index, offset, bytes;
      while (in >> length) {
        std::string name(length, '\0');
        in.get();
        in.read(name.data(), std::streamsize(length));
        if (!(in >> index >> offset >> bytes))
          throw IoError(file + ".index", "a broken line in the index of rank " + std::to_string(r) + "'s chunks");
        remote[{name, index}] = Remote{r, offset, bytes};
      }
    }
  }

  /// Rank 0, at commit: the chunks of the other ranks' rows, read from their shards, dataset
  /// by dataset. A chunk no shard holds is an error, never a hole of fill values.
  void writeRemoteChunks() {
    awaitShards();
    std::vector<unsigned char> bytes;
    for (auto& [name, ds] : datasets) {
      if (!ds.shared) continue;
      const hsize_t chunks = (ds.dims[0] + ds.chunkRows - 1) / ds.chunkRows;
      for (hsize_t k = ds.endRow / ds.chunkRows; k < chunks; ++k) {
        auto it = remote.find({name, k});
        if (it == remote.end())
          throw IoError(path, "no rank's shard holds chunk " + std::to_string(k) + " of " + name);
        bytes.resize(it->second.bytes);
        shards[size_t(it->second.rank)]->preadAll(bytes.data(), bytes.size(), it->second.offset);
        hsize_t offset[3] = {k * ds.chunkRows, 0, 0};
        errno = 0;
        if (H5Dwrite_chunk(ds.id, H5P_DEFAULT, 0, offset, bytes.size(), bytes.data()) < 0)
          throw IoError(path, "cannot write to the HDF5 output " + temp + ": " + systemReason());
      }
    }
  }

  /// A rank other than 0: the edge chunk, the rest of the queue, then the index, written last so
  /// that rank 0 never reads the index of a shard that is not whole.
  void commitShard() {
    for (auto& [name, ds] : datasets) {
      if (!ds.shared) continue;
      if (ds.nextRow != ds.endRow)
        throw IoError(path, name + ": " + std::to_string(ds.nextRow) + " of the rows up to " + std::to_string(ds.endRow) +
                                " this rank compresses were written");
      if (!ds.pending.empty()) {
        const hsize_t index = (ds.nextRow - 1) / ds.chunkRows;
        ds.pending.resize(size_t(ds.chunkRows) * ds.rowBytes, 0);
        submit(ds, index);
      }
    }
    tasks.wait();
    drain(0);
    RawFile(share.shardPath(share.rank) + ".index", O_WRONLY | O_CREAT | O_TRUNC)
        .pwriteAll(shardIndex.data(), shardIndex.size(), 0);
    committed = true;
  }

  void closeAll() {
    tasks.wait();
    queue.clear();
    for (auto& d : datasets)
      if (d.second.id >= 0) H5Dclose(d.second.id);
    datasets.clear();
    if (file >= 0) H5Fclose(file);
    file = -1;
  }
};

StoreWriter::StoreWriter(const std::string& path, const StoreInfo& info) : impl_(new Impl) {
  const QuietHdf5 quiet;
  impl_->path = path;
  impl_->pointCount = info.pointCount;
  impl_->temp = path + ".part";
  impl_->file = H5Fcreate(impl_->temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (impl_->file < 0) {
    const int err = errno;
    ::unlink(impl_->temp.c_str());  // HDF5 may have created it before its first write failed
    throw IoError(path, std::string("cannot create HDF5 output (") + impl_->temp + "): " + std::strerror(err));
  }
  impl_->cleanup = registerTempPath(impl_->temp);
  // A constructor that throws runs no destructor: the partial file goes here.
  try {
    writeStringAttr(impl_->file, "format", "mscale", path);
    writeScalarAttr<int64_t>(impl_->file, "format_version", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, path);
    writeStringAttr(impl_->file, "mscale_version", MSCALE_VERSION, path);
    writeStringAttr(impl_->file, "command", info.command, path);
    writeStringAttr(impl_->file, "config", info.config, path);
    writeStringAttr(impl_->file, "input", info.input, path);
    writeScalarAttr<uint64_t>(impl_->file, "point_count", H5T_STD_U64LE, H5T_NATIVE_UINT64, info.pointCount, path);
    writeScalarAttr<int64_t>(impl_->file, "complete", H5T_STD_I64LE, H5T_NATIVE_INT64, 0, path);
  } catch (...) {
    impl_->closeAll();
    ::unlink(impl_->temp.c_str());
    unregisterTempPath(impl_->cleanup);
    throw;
  }
}

StoreWriter::StoreWriter(const std::string& path, const StoreInfo& info, ChunkShare share) {
  if (share.ranks() > 1 && share.rank != 0) {
    impl_ = std::make_unique<Impl>();
    impl_->path = path;
    impl_->pointCount = info.pointCount;
    impl_->share = std::move(share);
    impl_->shard = std::make_unique<RawFile>(impl_->share.shardPath(impl_->share.rank), O_RDWR | O_CREAT | O_TRUNC);
    return;
  }
  StoreWriter root(path, info);
  impl_ = std::move(root.impl_);
  impl_->share = std::move(share);
}

StoreWriter::~StoreWriter() {
  if (!impl_) return;  // moved into the sharing writer that delegated to it
  const QuietHdf5 quiet;
  impl_->closeAll();
  if (impl_->shard) return;  // a shard is the work folder's, removed with it
  if (!impl_->committed) ::unlink(impl_->temp.c_str());
  unregisterTempPath(impl_->cleanup);
}

std::pair<uint64_t, uint64_t> StoreWriter::rowsToWrite() const {
  if (!impl_->sharded()) return {0, impl_->pointCount};
  uint64_t first = UINT64_MAX, end = 0;
  for (const auto& [name, ds] : impl_->datasets)
    if (ds.shared && ds.nextRow < ds.endRow)
      first = std::min<uint64_t>(first, ds.nextRow), end = std::max<uint64_t>(end, ds.endRow);
  return first < end ? std::make_pair(first, end) : std::make_pair(uint64_t(0), uint64_t(0));
}

const std::string& StoreWriter::path() const { return impl_->path; }

void StoreWriter::createDataset(const std::string& name, H5Type type, const std::vector<uint64_t>& dims,
                                const std::string& description, const std::string& units, RowsAre rows) {
  const QuietHdf5 quiet;
  if (dims.empty() || dims.size() > 3) throw IoError(impl_->path, name + ": datasets have 1 to 3 dimensions");
  std::vector<hsize_t> d(dims.begin(), dims.end());
  Impl::Dataset ds{-1, type, d, 0, 0, 0, d[0], false, {}, nullptr};
  size_t rowElems = 1;
  for (size_t k = 1; k < d.size(); ++k) rowElems *= size_t(d[k]);
  ds.rowBytes = rowElems * typeSize(type);
  if (d[0] > 0) ds.chunkRows = chunkRowsFor(d[0], ds.rowBytes);
  ds.shared = impl_->sharded() && rows == RowsAre::Points && d[0] > 0;
  if (ds.shared && d[0] != impl_->share.pointRows)
    throw std::logic_error("StoreWriter: " + name + " has " + std::to_string(d[0]) + " rows, not one per point");
  if (ds.shared) {
    // This rank's chunks are those whose first row is among its rows.
    const ChunkShare& sh = impl_->share;
    ds.nextRow = std::min(d[0], roundUp(sh.firstRow[size_t(sh.rank)], ds.chunkRows));
    ds.endRow = std::min(d[0], roundUp(sh.firstRow[size_t(sh.rank) + 1], ds.chunkRows));
  }
  if (impl_->shardOnly()) {
    auto& placed = impl_->datasets[name] = std::move(ds);
    placed.name = &impl_->datasets.find(name)->first;
    return;
  }
  ensureGroups(impl_->file, name);
  hid_t space = H5Screate_simple(int(d.size()), d.data(), nullptr);
  hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  if (d[0] > 0) {
    std::vector<hsize_t> chunk = d;
    chunk[0] = ds.chunkRows;
    H5Pset_chunk(plist, int(chunk.size()), chunk.data());
    H5Pset_shuffle(plist);
    H5Pset_deflate(plist, 1);
  }
  ds.id = H5Dcreate2(impl_->file, name.c_str(), fileType(type), space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  if (ds.id < 0) throw IoError(impl_->path, "cannot create dataset " + name);
  const hid_t id = ds.id;
  impl_->datasets[name] = std::move(ds);
  auto it = impl_->datasets.find(name);
  it->second.name = &it->first;
  writeStringAttr(id, "description", description, impl_->path);
  if (!units.empty()) writeStringAttr(id, "units", units, impl_->path);
}

void StoreWriter::writeRows(const std::string& name, uint64_t row0, uint64_t rows, const void* data) {
  const QuietHdf5 quiet;
  auto it = impl_->datasets.find(name);
  if (it == impl_->datasets.end()) throw IoError(impl_->path, "no such dataset " + name);
  if (rows == 0) return;
  auto& ds = it->second;
  const unsigned char* src = static_cast<const unsigned char*>(data);
  if (impl_->shardOnly() && !ds.shared) return;
  if (ds.shared) {  // only the rows of this rank's chunks
    const uint64_t from = std::max<uint64_t>(row0, ds.nextRow), to = std::min<uint64_t>(row0 + rows, ds.endRow);
    if (from >= to) return;
    src += size_t(from - row0) * ds.rowBytes;
    row0 = from;
    rows = to - from;
  }
  if (row0 != ds.nextRow)
    throw IoError(impl_->path, name + ": rows must be written in order (got row " + std::to_string(row0) +
                                   ", expected " + std::to_string(ds.nextRow) + ")");
  if (row0 + rows > ds.dims[0]) throw IoError(impl_->path, "rows beyond the end of " + name);
  const size_t chunkBytes = size_t(ds.chunkRows) * ds.rowBytes;
  size_t left = size_t(rows) * ds.rowBytes;
  while (left) {
    if (ds.pending.empty()) ds.pending.reserve(chunkBytes);
    const size_t take = std::min(left, chunkBytes - ds.pending.size());
    ds.pending.insert(ds.pending.end(), src, src + take);
    src += take;
    left -= take;
    ds.nextRow += take / ds.rowBytes;
    if (ds.pending.size() == chunkBytes) impl_->submit(ds, (ds.nextRow - 1) / ds.chunkRows);
  }
}

void StoreWriter::createGroup(const std::string& name, const std::string& description) {
  if (impl_->shardOnly()) return;
  const QuietHdf5 quiet;
  ensureGroups(impl_->file, name);
  if (H5Lexists(impl_->file, name.c_str(), H5P_DEFAULT) > 0) throw IoError(impl_->path, "group " + name + " exists");
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  hid_t g = H5Gcreate2(impl_->file, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (g < 0) throw IoError(impl_->path, "cannot create HDF5 group " + name);
  try {
    writeStringAttr(g, "description", description, impl_->path);
  } catch (...) {
    H5Gclose(g);
    throw;
  }
  H5Gclose(g);
}

void StoreWriter::setStringAttribute(const std::string& object, const std::string& name, const std::string& value) {
  if (impl_->shardOnly()) return;
  const QuietHdf5 quiet;
  writeStringAttr(impl_->object(object), name, value, impl_->path);
}
void StoreWriter::setIntAttribute(const std::string& object, const std::string& name, int64_t value) {
  if (impl_->shardOnly()) return;
  const QuietHdf5 quiet;
  writeScalarAttr<int64_t>(impl_->object(object), name, H5T_STD_I64LE, H5T_NATIVE_INT64, value, impl_->path);
}
void StoreWriter::setDoubleAttribute(const std::string& object, const std::string& name, double value) {
  if (impl_->shardOnly()) return;
  const QuietHdf5 quiet;
  writeScalarAttr<double>(impl_->object(object), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value, impl_->path);
}

void StoreWriter::commit() {
  const QuietHdf5 quiet;
  if (impl_->shardOnly()) {
    impl_->commitShard();
    return;
  }
  for (auto& [name, ds] : impl_->datasets) {
    if (ds.nextRow != ds.endRow)
      throw IoError(impl_->path, name + ": " + std::to_string(ds.nextRow) + " of " + std::to_string(ds.endRow) +
                                     " rows written");
    if (!ds.pending.empty()) {  // the edge chunk is stored whole, padded with zeros
      const hsize_t index = (ds.nextRow - 1) / ds.chunkRows;
      ds.pending.resize(size_t(ds.chunkRows) * ds.rowBytes, 0);
      impl_->submit(ds, index);
    }
  }
  impl_->tasks.wait();
  impl_->drain(0);
  if (impl_->sharded()) impl_->writeRemoteChunks();
  setIntAttribute("/", "complete", 1);
  errno = 0;
  herr_t r = 0;
  for (auto& d : impl_->datasets)  // closing a dataset may write its metadata
    if (H5Dclose(d.second.id) < 0) r = -1;
  impl_->datasets.clear();
  if (H5Fclose(impl_->file) < 0) r = -1;
  impl_->file = -1;
  if (r < 0) throw IoError(impl_->path, "closing the HDF5 output " + impl_->temp + " failed: " + systemReason());
  if (std::rename(impl_->temp.c_str(), impl_->path.c_str()) != 0)
    throw IoError(impl_->path, std::string("cannot rename the finished output into place: ") + std::strerror(errno));
  impl_->committed = true;
  unregisterTempPath(impl_->cleanup);
  impl_->cleanup = -1;
}

// ------------------------------------------------------------------------------- reader
struct StoreReader::Impl {
  std::string path;
  hid_t file = -1;
  hid_t open(const std::string& name) const {
    hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    if (d < 0) throw InputError(path, "no dataset " + name);
    return d;
  }
  template <class T>
  std::vector<T> read(const std::string& name, uint64_t row0, uint64_t rows, hid_t mtype) const {
    hid_t d = open(name);
    hid_t fspace = H5Dget_space(d);
    const int rank = H5Sget_simple_extent_ndims(fspace);
    std::vector<hsize_t> dims(size_t(std::max(rank, 1)), 1);
    if (rank > 0) H5Sget_simple_extent_dims(fspace, dims.data(), nullptr);
    if (rows == UINT64_MAX) rows = dims[0] - std::min<hsize_t>(row0, dims[0]);
    if (row0 + rows > dims[0]) {
      H5Sclose(fspace);
      H5Dclose(d);
      throw InputError(path, "rows beyond the end of " + name);
    }
    std::vector<hsize_t> start(dims.size(), 0), count = dims;
    start[0] = row0;
    count[0] = rows;
    size_t n = 1;
    for (auto c : count) n *= size_t(c);
    std::vector<T> out(n);
    herr_t r = 0;
    if (n) {
      if (rank > 0) H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
      hid_t mspace = rank > 0 ? H5Screate_simple(rank, count.data(), nullptr) : H5Screate(H5S_SCALAR);
      r = H5Dread(d, mtype, mspace, fspace, H5P_DEFAULT, out.data());
      H5Sclose(mspace);
    }
    H5Sclose(fspace);
    H5Dclose(d);
    if (r < 0) throw InputError(path, "cannot read " + name);
    return out;
  }
};

StoreReader::StoreReader(const std::string& path) : impl_(new Impl) {
  const QuietHdf5 quiet;
  impl_->path = path;
  if (::access(path.c_str(), R_OK) != 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st{};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw InputError(path, "is a folder, not an HDF5 file");
  impl_->file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (impl_->file < 0) {
    // HDF5 says why on its error stack; a file cut short (an interrupted copy or download)
    // deserves its own message: "truncated file: eof = 10000000, ..., stored_eof = 21745325".
    std::string why;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_UPWARD,
        [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
          if (e->desc && std::strstr(e->desc, "truncated file")) *static_cast<std::string*>(out) = e->desc;
          return 0;
        },
        &why);
    // HDF5 compares eof + base_addr (a user block, as h5jam writes, comes before the base) with
    // stored_eof, which counts from the file's start.
    unsigned long long has = 0, base = 0, needs = 0;
    const char* eof = std::strstr(why.c_str(), "eof = ");
    const char* at = std::strstr(why.c_str(), "base_addr = ");
    const char* stored = std::strstr(why.c_str(), "stored_eof = ");
    if (eof && stored && std::sscanf(eof, "eof = %llu", &has) == 1 && std::sscanf(stored, "stored_eof = %llu", &needs) == 1) {
      if (at) std::sscanf(at, "base_addr = %llu", &base);
      throw InputError(path, "truncated HDF5 file: " + std::to_string(has + base) + " of its " + std::to_string(needs) +
                                 " bytes (an interrupted copy?)");
    }
    throw InputError(path, "not an HDF5 file");
  }
}

StoreReader::~StoreReader() {
  const QuietHdf5 quiet;
  if (impl_->file >= 0) H5Fclose(impl_->file);
}

const std::string& StoreReader::path() const { return impl_->path; }

void StoreReader::requireComplete(const std::string& expected) const {
  const QuietHdf5 quiet;
  const bool ours = hasAttribute("/", "format") && stringAttribute("/", "format") == "mscale";
  if (!ours)
    throw InputError(impl_->path, "not an mscale store (no root attribute format = \"mscale\": an HDF5 file of another "
                                  "program?); expected " + expected);
  if (!hasAttribute("/", "complete") || intAttribute("/", "complete") != 1)
    throw InputError(impl_->path, "the store is incomplete (no root attribute complete = 1: an interrupted or failed "
                                  "run?); run the command that writes it again");
}

namespace {
std::string shapeText(const std::vector<uint64_t>& dims) {
  if (dims.empty()) return "a scalar";
  std::string s;
  for (size_t k = 0; k < dims.size(); ++k)
    s += (k ? " x " : "") + (dims[k] == StoreReader::kAny ? std::string("any") : std::to_string(dims[k]));
  return s;
}
}  // namespace

std::vector<uint64_t> StoreReader::require(const std::string& name, const std::vector<uint64_t>& shape, bool floating) const {
  const QuietHdf5 quiet;
  if (!has(name)) throw InputError(impl_->path, "no dataset " + name + " (a store of another kind, or damaged)");
  const auto d = dims(name);  // InputError when `name` is a group
  bool fits = d.size() == shape.size();
  for (size_t k = 0; fits && k < d.size(); ++k) fits = shape[k] == kAny || shape[k] == d[k];
  if (!fits) throw InputError(impl_->path, name + " is " + shapeText(d) + ", expected " + shapeText(shape));
  const H5Type t = type(name);  // InputError for compound, string, ... types
  if (floating && t != H5Type::Float32 && t != H5Type::Float64)
    throw InputError(impl_->path, name + " holds integers, expected floating-point values");
  return d;
}

void throwNotFinite(const std::string& file, const std::string& name, size_t row, double value) {
  throw InputError(file, name + ": " + (std::isnan(value) ? "NaN" : "an infinite value") + " in row " + std::to_string(row) +
                             " (every value of this dataset must be a number)");
}

bool StoreReader::has(const std::string& name) const {
  const QuietHdf5 quiet;
  // H5Lexists needs every intermediate group to exist.
  for (size_t p = name.find('/', 1); p != std::string::npos; p = name.find('/', p + 1))
    if (H5Lexists(impl_->file, name.substr(0, p).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(impl_->file, name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<uint64_t> StoreReader::dims(const std::string& name) const {
  const QuietHdf5 quiet;
  hid_t d = impl_->open(name);
  hid_t s = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(s);
  std::vector<hsize_t> dims(size_t(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return {dims.begin(), dims.end()};
}

H5Type StoreReader::type(const std::string& name) const {
  const QuietHdf5 quiet;
  hid_t d = impl_->open(name);
  hid_t t = H5Dget_type(d);
  const H5T_class_t cls = H5Tget_class(t);
  const size_t size = H5Tget_size(t);
  const H5T_sign_t sign = cls == H5T_INTEGER ? H5Tget_sign(t) : H5T_SGN_NONE;
  H5Tclose(t);
  H5Dclose(d);
  if (cls == H5T_FLOAT && size == 4) return H5Type::Float32;
  if (cls == H5T_FLOAT && size == 8) return H5Type::Float64;
  if (cls == H5T_INTEGER) {
    const bool s = sign == H5T_SGN_2;
    switch (size) {
      case 1: return s ? H5Type::Int8 : H5Type::UInt8;
      case 2: return s ? H5Type::Int16 : H5Type::UInt16;
      case 4: return s ? H5Type::Int32 : H5Type::UInt32;
      case 8: return s ? H5Type::Int64 : H5Type::UInt64;
      default: break;
    }
  }
  throw InputError(impl_->path, name + ": not a numeric dataset of 1 to 8 bytes");
}

std::vector<std::string> StoreReader::members(const std::string& group) const {
  const QuietHdf5 quiet;
  hid_t g = H5Gopen2(impl_->file, group.c_str(), H5P_DEFAULT);
  if (g < 0) throw InputError(impl_->path, "no group " + group);
  H5G_info_t info;
  std::vector<std::string> names;
  if (H5Gget_info(g, &info) >= 0) {
    hid_t gcpl = H5Gget_create_plist(g);
    unsigned flags = 0;
    H5Pget_link_creation_order(gcpl, &flags);
    H5Pclose(gcpl);
    const H5_index_t index = (flags & H5P_CRT_ORDER_INDEXED) ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t len = H5Lget_name_by_idx(g, ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (len < 0) continue;
      std::string n(size_t(len) + 1, '\0');
      H5Lget_name_by_idx(g, ".", index, H5_ITER_INC, i, n.data(), n.size(), H5P_DEFAULT);
      n.resize(size_t(len));
      names.push_back(n);
    }
  }
  H5Gclose(g);
  return names;
}

std::vector<std::string> StoreReader::datasets() const {
  std::vector<std::string> out;
  auto visit = [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
    return 0;
  };
  if (H5Ovisit2(impl_->file, H5_INDEX_NAME, H5_ITER_INC, visit, &out, H5O_INFO_BASIC) < 0)
    throw InputError(impl_->path, "cannot list the datasets");
  return out;
}

std::vector<double> StoreReader::readDouble(const std::string& n, uint64_t r0, uint64_t r) const {
  const QuietHdf5 quiet;
  return impl_->read<double>(n, r0, r, H5T_NATIVE_DOUBLE);
}
std::vector<float> StoreReader::readFloat(const std::string& n, uint64_t r0, uint64_t r) const {
  const QuietHdf5 quiet;
  return impl_->read<float>(n, r0, r, H5T_NATIVE_FLOAT);
}
std::vector<uint8_t> StoreReader::readUInt8(const std::string& n, uint64_t r0, uint64_t r) const {
  const QuietHdf5 quiet;
  return impl_->read<uint8_t>(n, r0, r, H5T_NATIVE_UINT8);
}

bool StoreReader::hasAttribute(const std::string& object, const std::string& name) const {
  const QuietHdf5 quiet;
  return H5Aexists_by_name(impl_->file, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string StoreReader::stringAttribute(const std::string& object, const std::string& name) const {
  const QuietHdf5 quiet;
  hid_t a = H5Aopen_by_name(impl_->file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw InputError(impl_->path, "no attribute " + object + ":" + name);
  hid_t t = H5Aget_type(a);
  std::string s;
  herr_t r = -1;
  if (H5Tget_class(t) == H5T_STRING) {
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_cset(mt, H5Tget_cset(t));
    if (H5Tis_variable_str(t) > 0) {  // what mscale writes
      H5Tset_size(mt, H5T_VARIABLE);
      char* text = nullptr;
      r = H5Aread(a, mt, &text);
      if (r >= 0 && text) s = text;
      if (text) H5free_memory(text);
    } else {  // fixed-length: files of earlier versions, other writers
      const size_t n = H5Tget_size(t);
      s.assign(n + 1, '\0');
      H5Tset_size(mt, n + 1);
      r = H5Aread(a, mt, s.data());
      s.resize(std::strlen(s.c_str()));
    }
    H5Tclose(mt);
  }
  H5Tclose(t);
  H5Aclose(a);
  if (r < 0) throw InputError(impl_->path, "attribute " + object + ":" + name + " is not a readable string");
  return s;
}

namespace {
/// One scalar attribute converted by HDF5 to the native type `type` (T's).
template <class T>
T scalarAttribute(hid_t file, const std::string& path, const std::string& object, const std::string& name, hid_t type) {
  hid_t a = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) throw InputError(path, "no attribute " + object + ":" + name);
  T v = 0;
  H5Aread(a, type, &v);
  H5Aclose(a);
  return v;
}
}  // namespace

int64_t StoreReader::intAttribute(const std::string& object, const std::string& name) const {
  const QuietHdf5 quiet;
  return scalarAttribute<int64_t>(impl_->file, impl_->path, object, name, H5T_NATIVE_INT64);
}

double StoreReader::doubleAttribute(const std::string& object, const std::string& name) const {
  const QuietHdf5 quiet;
  return scalarAttribute<double>(impl_->file, impl_->path, object, name, H5T_NATIVE_DOUBLE);
}

}  // namespace mscale::io
