// The HDF5 store of DESIGN §4: one serial writer, datasets chunked along points, root
// attributes, `complete` set last and the file renamed into place only when whole.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mscale/core/scalar_type.h"
#include "mscale/io/chunk_share.h"

namespace mscale::io {

enum class H5Type { Float64, Float32, UInt8, Int64, UInt64, Int8, Int16, UInt16, Int32, UInt32 };

/// The HDF5 type that stores a scan's scalar type unchanged (uint8 red stays uint8), and back.
H5Type h5TypeOf(ScalarType t);
ScalarType scalarTypeOf(H5Type t);

/// Root attributes every mscale HDF5 file carries (DESIGN §4).
struct StoreInfo {
  std::string command;  // the command line
  std::string config;   // effective TOML text
  std::string input;    // input file name
  uint64_t pointCount = 0;
};

/// What a dataset's rows are: a distributed run shares the compression of per-point datasets.
enum class RowsAre { Points, Other };

/// Writes "<path>.part", then `commit()` sets `complete` = 1, closes and renames it to
/// `path`. Destroyed without commit, it removes the partial file. Not thread-safe by design:
/// the engine's single writer node owns it.
class StoreWriter {
 public:
  StoreWriter(const std::string& path, const StoreInfo& info);
  /// A writer of a distributed run (share.ranks() > 1). writeRows keeps, of a per-point
  /// dataset, only the rows of this rank's chunks (rowsToWrite()). On rank 0, the output as
  /// above; commit() adds the other ranks' chunks. On the other ranks, no HDF5 file: the calls
  /// for other datasets, groups and attributes do nothing, and commit() writes the shard and
  /// its index.
  StoreWriter(const std::string& path, const StoreInfo& info, ChunkShare share);
  ~StoreWriter();
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  /// A dataset of shape dims (dims[0] = rows); chunked along rows, shuffle + gzip level 1.
  void createDataset(const std::string& name, H5Type type, const std::vector<uint64_t>& dims,
                     const std::string& description, const std::string& units = "",
                     RowsAre rows = RowsAre::Other);
  /// Writes rows [row0, row0 + rows) from a dense row-major buffer of the dataset's type.
  void writeRows(const std::string& name, uint64_t row0, uint64_t rows, const void* data);
  /// A group whose members keep the order they were created in (readers list them in that
  /// order), with a `description` attribute.
  void createGroup(const std::string& name, const std::string& description);
  /// Strings are variable-length UTF-8 (H5T_CSET_UTF8): h5py reads them as str.
  void setStringAttribute(const std::string& object, const std::string& name, const std::string& value);
  void setIntAttribute(const std::string& object, const std::string& name, int64_t value);
  void setDoubleAttribute(const std::string& object, const std::string& name, double value);
  void commit();
  const std::string& path() const;
  /// The rows [first, second) of the points a caller must hand to writeRows, once every dataset
  /// is created: all of them, or in a distributed run the rows of this rank's chunks.
  std::pair<uint64_t, uint64_t> rowsToWrite() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads a store (or any HDF5 file) for tools and tests.
class StoreReader {
 public:
  /// InputError (exit 2) naming the file when it cannot be read or is not an HDF5 file.
  explicit StoreReader(const std::string& path);
  ~StoreReader();
  const std::string& path() const;

  /// Any extent, in a shape given to require().
  static constexpr uint64_t kAny = UINT64_MAX;
  /// Refuses (InputError naming the file) what is not a whole mscale store: an HDF5 file of
  /// another program (no root attribute format = "mscale") or one an interrupted or failed run
  /// left (no `complete` = 1). `expected` says what the caller reads, e.g. "an `mscale analyze` output".
  void requireComplete(const std::string& expected) const;
  /// Refuses (InputError naming the file and the dataset) a dataset that is missing, has not the
  /// extents of `shape` (kAny: any; the rank must match) or, with `floating`, is not of a
  /// floating-point type. Returns its extents.
  std::vector<uint64_t> require(const std::string& name, const std::vector<uint64_t>& shape, bool floating) const;
  bool has(const std::string& name) const;
  std::vector<uint64_t> dims(const std::string& name) const;
  /// The stored type of a dataset; InputError for a type mscale does not write (compound, ...).
  H5Type type(const std::string& name) const;
  /// Names of the members of a group, in creation order when the group tracks it, else by name.
  std::vector<std::string> members(const std::string& group) const;
  /// Every dataset of the file, by path ("/gls/tau"), in name order.
  std::vector<std::string> datasets() const;
  /// Reads rows [row0, row0 + rows) converted to double (or all rows with rows = UINT64_MAX).
  std::vector<double> readDouble(const std::string& name, uint64_t row0 = 0, uint64_t rows = UINT64_MAX) const;
  std::vector<float> readFloat(const std::string& name, uint64_t row0 = 0, uint64_t rows = UINT64_MAX) const;
  std::vector<uint8_t> readUInt8(const std::string& name, uint64_t row0 = 0, uint64_t rows = UINT64_MAX) const;
  /// Reads fixed-length and variable-length string attributes alike.
  std::string stringAttribute(const std::string& object, const std::string& name) const;
  int64_t intAttribute(const std::string& object, const std::string& name) const;
  double doubleAttribute(const std::string& object, const std::string& name) const;
  bool hasAttribute(const std::string& object, const std::string& name) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Refuses (InputError naming the file, the dataset and the row) NaN or infinite values in
/// `values`, rows of `width` values of dataset `name`: for the datasets whose every value must
/// be a number (positions, scales, displacements), unlike the GLS fields where NaN marks an
/// undefined fit.
[[noreturn]] void throwNotFinite(const std::string& file, const std::string& name, size_t row, double value);
template <class T>
void requireFinite(const std::string& file, const std::string& name, const std::vector<T>& values, size_t width) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!(values[i] - values[i] == 0)) throwNotFinite(file, name, i / width, double(values[i]));
}

}  // namespace mscale::io
