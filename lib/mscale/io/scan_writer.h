// Scan writers: streaming PLY (binary, with scalar fields for CloudCompare and MeshLab), and
// PCD, LAS and XYZ writers used by `mscale synth` and by the round-trip tests.
#pragma once
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"

namespace mscale::io {

/// The columns a writer is given up front, before any point.
struct ScanLayout {
  uint64_t points = 0;
  uint64_t faces = 0;
  bool normals = false;
  std::vector<std::pair<std::string, ScalarType>> attributes;
  std::vector<std::string> comments;
};

/// A file written in chunks. Writers create `path` directly; callers that need atomicity
/// write to a temporary name and rename (see AtomicFile).
class ScanWriter {
 public:
  virtual ~ScanWriter() = default;
  /// Appends the points of chunk; attributes must be in the layout's order.
  virtual void write(const PointSet& chunk) = 0;
  virtual void writeFaces(const std::vector<Triangle>& faces) { (void)faces; }
  /// Flushes and checks that the announced number of points was written.
  virtual void close() = 0;
};

enum class PlyEncoding { BinaryLittleEndian, BinaryBigEndian, Ascii };
enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

std::unique_ptr<ScanWriter> createPlyWriter(const std::string& path, const ScanLayout& layout,
                                            PlyEncoding encoding = PlyEncoding::BinaryLittleEndian,
                                            ScalarType positionType = ScalarType::Float64);
/// binary_compressed buffers the whole cloud (the format stores fields one after another).
std::unique_ptr<ScanWriter> createPcdWriter(const std::string& path, const ScanLayout& layout,
                                            PcdEncoding encoding = PcdEncoding::Binary);
/// LAS 1.4 (1.2 for formats 0-3) with scale `scale` and the given offset; attributes named
/// as the LAS reader names them are stored, others dropped.
std::unique_ptr<ScanWriter> createLasWriter(const std::string& path, const ScanLayout& layout, int pointFormat,
                                            const double offset[3], double scale);
std::unique_ptr<ScanWriter> createXyzWriter(const std::string& path, const ScanLayout& layout);

/// Chooses the writer from the extension (.ply binary, .pcd binary, .las format 0, .xyz).
std::unique_ptr<ScanWriter> createScanWriter(const std::string& path, const ScanLayout& layout);

/// Writes a whole PointSet (points, normals, attributes, faces) by extension.
void writeScan(const std::string& path, const PointSet& points);

/// writeScan under a temporary name, renamed to `path` when whole (AtomicFile): a failure or a
/// kill leaves no file that looks complete. `comments` go in a PLY's header (other formats have
/// no place for them and leave them out).
void writeScanAtomically(const std::string& path, const PointSet& points, const std::vector<std::string>& comments = {});

/// Refuses (UsageError, exit 2) an output name that does not end in `extension` (".ply", ".h5";
/// any case): a writer of one format must not put it under another's name. `option` names
/// where the name came from ("-o", "output").
void requireExtension(const std::string& option, const std::string& path, const std::string& extension,
                      const std::string& format);

/// Throws IoError (exit 1) naming `path` when its folder does not exist or is not writable,
/// and UsageError (exit 2) when `path` is a folder: checked before a long run starts, not after it.
void checkWritable(const std::string& path);

/// Throws UsageError (exit 2) naming both when the output `path` (given as `option`) is the
/// same file as one of `inputs`: compared by device and inode, so symlinks, hard links and
/// "./" spellings count. An output that does not exist yet cannot be an input.
void refuseInputAsOutput(const std::string& option, const std::string& path, const std::vector<std::string>& inputs);

/// An exclusive lock on "<output>.lock" held while a run writes `output`: a second run on the
/// same output is refused (UsageError, exit 2) with the holder's pid, before it touches anything.
/// The lock file holds the pid of its holder and is removed when the lock is released.
class OutputLock {
 public:
  explicit OutputLock(const std::string& output);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
  int cleanup_ = -1;  // registerTempPath handle: a signal removes the lock file too
};

/// A file written under "<path>.part" and renamed to `path` by commit(); removed if never
/// committed, also when SIGINT or SIGTERM ends a subcommand that keeps their default action
/// (registerTempPath). Nothing that looks complete is ever left by a failed run.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  const std::string& tempPath() const { return temp_; }
  const std::string& path() const { return path_; }
  void commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
  int cleanup_ = -1;
};

/// Writes `text` to `path` through an AtomicFile, every write and the close checked: IoError
/// naming `path` (exit 1) when one fails, and nothing under the name.
void writeTextFile(const std::string& path, const std::string& text);

/// A folder of outputs built under "<path>.part" beside `path` and moved into place by
/// commit(): a new folder appears under its name only when complete; into an existing folder
/// each file is renamed, whole, over its old version, and the files an earlier run of the same
/// command left there (those `earlierOutput` claims by name) that this one did not write are
/// removed; other files in it are left alone.
/// Removed with its files if never committed, and by a signal as AtomicFile. A stale
/// "<path>.part" of a killed run is removed first (the caller holds the output's lock).
class StagedFolder {
 public:
  explicit StagedFolder(std::string path);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  const std::string& tempPath() const { return temp_; }
  void commit(const std::function<bool(const std::string& name)>& earlierOutput = {});

 private:
  std::string path_, temp_;
  bool committed_ = false;
  int cleanup_ = -1;
};

}  // namespace mscale::io
