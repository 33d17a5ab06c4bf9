// An analysis in memory (the arrays of an `mscale analyze` store, DESIGN §4), and the store
// it is written to and read from: one writer for the CLI's row blocks and a library caller's
// whole arrays, so that both give the same file.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/store_attributes.h"

namespace mscale::multiscale {

/// The datasets of an analyze store, rows in input order (N points, L scales, coarsest first).
/// Row-major: field(i, l) is at [i * L + l], vectors at [3 * (i * L + l) + k].
struct AnalysisArrays {
  PointSet points;                   // /points/position, /points/normal, attributes, /mesh/faces
  std::vector<uint8_t> normalStatus; // /points/normal_status when normals were estimated, else empty
  std::vector<double> t;             // /scales/t, strictly decreasing
  double spacing = 0;                // /scales/t attribute `spacing`
  std::vector<double> base;          // /multiscale/base, N x 3: P^0
  std::vector<float> displacement;   // /multiscale/displacement, N x L x 3: D^l
  std::vector<float> eta;            // /gls/eta, N x L x 3
  std::vector<float> tau, kappa, variation, beta;  // /gls/{tau,kappa,variation}, /pertinence/beta, N x L
  std::vector<uint8_t> status;       // /gls/status, N x L (bits: AnalyzeStage)
  std::string config;                // the effective [analyze] table (root attribute `config`)

  size_t size() const { return points.size(); }
  size_t levels() const { return t.size(); }
  /// Sizes every per-point array for n points of L levels (values unset).
  void resize(size_t n, size_t L);
};

/// Writes an analyze store under "<path>.part" and renames it when committed. Rows come in
/// blocks (`write` with the block's arrays, sized for its rows) in input order.
class AnalysisStoreWriter {
 public:
  /// `columns`: the point attributes written to /points/<name>; `normalStatus`: whether
  /// /points/normal_status is written (this run's estimate, not the input's).
  AnalysisStoreWriter(const std::string& path, const io::StoreInfo& info, const std::vector<double>& t,
                      double spacing, const io::AttributeColumns& columns, bool normalStatus,
                      const std::vector<Triangle>& faces);
  ~AnalysisStoreWriter();
  void write(const AnalysisArrays& block);
  void commit();

 private:
  io::StoreWriter store_;
  io::AttributeColumns columns_;
  bool normalStatus_;
  uint64_t row_ = 0;
};

/// Writes `a` as a whole store (the CLI's layout, with `info` as provenance; a.config when
/// info.config is empty).
void saveAnalysis(const std::string& path, const AnalysisArrays& a, const io::StoreInfo& info);

/// Reads a whole analyze store: InputError naming the file and the dataset for anything that is
/// not a complete `mscale analyze` output (a missing dataset, a wrong shape, non-finite
/// positions, scales or displacements).
AnalysisArrays loadAnalysis(const std::string& path);

}  // namespace mscale::multiscale
