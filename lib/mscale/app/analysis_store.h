// The store of an analysis (`mscale analyze`, DESIGN §4), written and read: one writer for the
// CLI's row blocks and a library caller's whole arrays, so that both give the same file.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/multiscale/analysis_arrays.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/store_attributes.h"

namespace mscale::app {

/// Writes an analyze store under "<path>.part" and renames it when committed. Rows come in
/// blocks (`write` with the block's arrays, sized for its rows) in input order.
class AnalysisStoreWriter {
 public:
  /// `columns`: the point attributes written to /points/<name>; `normalStatus`: whether
  /// /points/normal_status is written (this run's estimate, not the input's); `share`: a
  /// distributed run's (engine::Job::chunkShare); `keepBits`: the mantissa bits the float32
  /// fields were rounded to (AnalyzeParams::keepBits), recorded on each as the netCDF attribute
  /// kBitRoundAttribute (core/bit_round.h); 0 records nothing.
  AnalysisStoreWriter(const std::string& path, const io::StoreInfo& info, const std::vector<double>& t,
                      double spacing, const io::AttributeColumns& columns, bool normalStatus,
                      const std::vector<Triangle>& faces, int keepBits = 0, io::ChunkShare share = {});
  ~AnalysisStoreWriter();
  /// The rows `write` takes, in blocks from the first (io::StoreWriter::rowsToWrite).
  std::pair<uint64_t, uint64_t> rowsToWrite() const { return store_.rowsToWrite(); }
  void write(const multiscale::AnalysisArrays& block);
  void commit();

 private:
  io::StoreWriter store_;
  io::AttributeColumns columns_;
  bool normalStatus_;
  uint64_t row_ = 0;
};

/// Writes `a` as a whole store (the CLI's layout, with `info` as provenance; a.config when
/// info.config is empty).
void saveAnalysis(const std::string& path, const multiscale::AnalysisArrays& a, const io::StoreInfo& info);

/// Reads a whole analyze store: InputError naming the file and the dataset for anything that is
/// not a complete `mscale analyze` output (a missing dataset, a wrong shape, non-finite
/// positions, scales or displacements).
multiscale::AnalysisArrays loadAnalysis(const std::string& path);

}  // namespace mscale::app
