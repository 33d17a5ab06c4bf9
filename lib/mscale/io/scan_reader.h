// ScanReader: streaming readers of PLY, PCD, LAS, XYZ/PTS, OBJ and OFF in bounded chunks.
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"

namespace mscale::io {

/// What a file says about itself before its body is read.
struct ScanHeader {
  std::string format;   // "ply", "pcd", "las", "xyz", "obj", "off"
  std::string variant;  // e.g. "binary_little_endian", "binary_compressed", "1.4 point format 6"
  uint64_t records = 0; // point records in the body (before NaN points are dropped)
  bool recordsKnown = true;  // false for XYZ, whose count is known only after reading
  uint64_t faceRecords = 0;
  std::vector<std::pair<std::string, ScalarType>> attributes;
  bool hasNormals = false;
  /// Sensor origin: PCD VIEWPOINT of an organized cloud or a non-default one.
  std::optional<std::array<double, 3>> viewpoint;
  uint32_t width = 0, height = 0;  // PCD organisation (height > 1: organized)
  std::vector<std::string> comments;  // PLY comment and obj_info lines, OBJ/OFF # lines
};

/// Reads one scan. Points come in chunks of at most `maxPoints` through `read`; faces (as
/// triangles, polygons fanned, strips expanded) through `readFaces` once all points are read.
/// NaN points are dropped and counted (point clouds only); infinite coordinates, truncation
/// and any malformed record throw InputError naming the file and the record.
/// Ids are consecutive over the points kept, from 0: output row i is kept point i.
class ScanReader {
 public:
  virtual ~ScanReader() = default;
  const ScanHeader& header() const { return header_; }
  const std::string& path() const { return path_; }
  uint64_t nanDropped() const { return nanDropped_; }
  /// Input normals read so far that were not unit vectors and were made unit, and those that
  /// were not finite and became zero (none).
  uint64_t normalsMadeUnit() const { return normalsMadeUnit_; }
  uint64_t normalsDropped() const { return normalsDropped_; }
  /// Input normals read so far that are (0, 0, 0) as the fits take them (none): given so, or
  /// not finite.
  uint64_t normalsNone() const { return normalsNone_; }
  uint64_t pointsRead() const { return nextId_; }

  /// Clears `chunk`, sets its attribute columns and fills it with up to maxPoints points.
  /// Returns the number of points delivered; 0 when the body is exhausted.
  size_t read(PointSet& chunk, size_t maxPoints);
  /// All faces, triangulated. Call after `read` returned 0. Empty for point clouds.
  virtual std::vector<Triangle> readFaces() { return {}; }
  /// Makes `read` deliver the point records [first, end) only, for one rank of a distributed
  /// run that reads its own slice of the input. Call before the first `read`. False, with
  /// nothing changed, for the bodies that can only be read from their start: text, PCD
  /// binary_compressed, PLY whose vertex records (or the elements before them) hold lists.
  /// Ids then count from 0 at `first`'s first kept point. The final slice ends at the end of
  /// the body, whose tail checks (nothing after the records) run as in a whole read.
  bool readSlice(uint64_t first, uint64_t end);

 protected:
  explicit ScanReader(std::string path) : path_(std::move(path)) {}
  /// Appends up to maxRecords raw records to chunk (NaN points included); returns records
  /// consumed, 0 at end of body.
  virtual size_t readRecords(PointSet& chunk, size_t maxRecords) = 0;
  /// Moves to point record `record` (< header().records); false when the format cannot.
  virtual bool seekRecord(uint64_t /*record*/) { return false; }
  /// The record index the next readRecords call starts at (for messages).
  uint64_t recordIndex_ = 0;
  uint64_t recordEnd_ = UINT64_MAX;  // readSlice's end
  ScanHeader header_;
  std::string path_;

 private:
  /// Makes an input normal unit, or zero when it is not finite (counted below).
  void normaliseNormal(float* n);
  uint64_t normalsMadeUnit_ = 0, normalsDropped_ = 0, normalsNone_ = 0;
  uint64_t nanDropped_ = 0;
  uint64_t nextId_ = 0;
};

/// Opens any supported scan; the format is chosen by extension and checked against the
/// file's magic. Throws InputError for unknown formats, LAZ and unreadable files.
std::unique_ptr<ScanReader> openScan(const std::string& path);

/// Reads a whole scan into memory (points, normals, attributes, faces).
PointSet readScan(const std::string& path, ScanHeader* header = nullptr, uint64_t* nanDropped = nullptr);

/// Checks face indices against the vertex count; throws InputError naming the face.
void validateFaces(const std::string& path, const std::vector<Triangle>& faces, uint64_t vertexCount);

}  // namespace mscale::io
