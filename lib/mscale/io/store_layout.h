// The HDF5 layout of every store mscale writes (DESIGN §4), declared once: each dataset's name,
// type, shape, description and units. The writers create datasets from these declarations, the
// readers name them by them, and tests check the written files and docs/hdf5-layout.md against
// the same table.
#pragma once
#include <cstddef>
#include <vector>

#include "mscale/io/hdf5_store.h"

namespace mscale::io {

/// One dataset of the layout. `shape` names the extents by their letters (N points, L scales,
/// V vertices, F faces, R radii, S saved flow steps, K keypoints), e.g. "N x L x 3"; its rank is
/// the number of extents. `writers` lists the subcommands whose stores hold it.
struct DatasetSpec {
  const char* path;
  H5Type type;
  const char* shape;
  const char* description;
  const char* units;  // "" when the values have none
  const char* writers;
  size_t rank() const;
};

/// Every dataset declared below, in the order of docs/hdf5-layout.md.
const std::vector<const DatasetSpec*>& storeLayout();
/// The HDF5 type name of the layout and the docs ("float64", "uint8", ...).
const char* h5TypeName(H5Type t);

/// Creates `spec` with these extents (their number must be the spec's rank: std::logic_error
/// otherwise, a bug in the writer, not in its input).
void createDataset(StoreWriter& w, const DatasetSpec& spec, const std::vector<uint64_t>& dims);

namespace layout {
// Points: every point-indexed store (normals, analyze). kPointFaces: the triangles of a mesh
// read as points (rows of /points); kMeshFaces: those of a mesh store (rows of /mesh/vertices).
extern const DatasetSpec kPosition, kNormal, kNormalStatus, kAttribute, kPointFaces;
// analyze (seed 002 §3-§4.2).
extern const DatasetSpec kScales, kBase, kDisplacement, kTau, kKappa, kEta, kVariation, kFitStatus, kBeta;
// edit --h5 (seed 002 §5).
extern const DatasetSpec kEditedPosition, kEditedNormal, kEditWeight, kEditOffset;
// Meshes: curvature and igss.
extern const DatasetSpec kMeshVertices, kMeshFaces;
// curvature (seed 001 §3.1), also OUTDIR/curvature.h5 of salient.
extern const DatasetSpec kRadii, kK1, kK2, kMean, kGaussian, kDir1, kDir2, kCurvatureNormal, kCurvatureStatus;
// igss (seed 000).
extern const DatasetSpec kFlowTime, kFlowCurvature, kKeypointVertex, kKeypointScale, kKeypointTime,
    kKeypointResponse, kKeypointRadius, kSaliency;
}  // namespace layout

}  // namespace mscale::io
