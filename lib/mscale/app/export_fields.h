// `mscale export`: the per-point fields of an mscale HDF5 file as scalar properties of a binary
// PLY that CloudCompare and MeshLab display, with the input's attributes and faces.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mscale/core/config.h"

namespace mscale::app {

struct ExportRequest {
  /// Short names (normal, tau, beta, an input attribute, ...), dataset paths ("/gls/tau"),
  /// `level` (the points P^l of decomposition level l, seed 002 Eq. 3) or `keypoints` (alone:
  /// an igss output's keypoints as points), and `saliency`/`curvature` of an igss output.
  std::vector<std::string> fields;
  bool fieldsGiven = false;     // false: `normal` when the file has normals, else none
  std::optional<int64_t> scale; // the level, radius or saved step of N x L fields
  std::string command;          // for the PLY's header comments

  /// The keys of an [export] table (configs/export.toml): field (a name or a comma-separated
  /// list) and scale.
  static const char* configKeys() { return "field,scale"; }
  /// The request an [export] table makes (command left empty); UsageError for a scale that is not
  /// a whole number >= 0.
  static ExportRequest fromConfig(const Config& c);
  /// Appends the fields of a comma-separated list, empty items skipped (as `--field a,,b`).
  void addFields(const std::string& list);
};

/// Writes `output` (atomically) from `file`: x y z (P^l for `level`), nx ny nz for `normal`, the
/// fields (N x 3 as NAME_x NAME_y NAME_z; N x L at `scale`, named by its t or radius: beta_t0.0123,
/// k1_r0.03), every /points/attributes column, the faces, and header comments giving the command
/// and each field's provenance. InputError naming the file and dataset for a file that is not a
/// complete mscale store or lacks a field; UsageError for a missing or out-of-range scale.
void exportFields(const std::string& file, const std::string& output, const ExportRequest& request);

}  // namespace mscale::app
