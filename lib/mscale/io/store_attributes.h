// The /points/attributes/NAME and /mesh/faces parts of the HDF5 layout (DESIGN §4): the input's
// per-point attributes and triangles, written by normals, analyze and edit, read by edit and export.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "mscale/core/point_set.h"
#include "mscale/io/hdf5_store.h"

namespace mscale::io {

using AttributeColumns = std::vector<std::pair<std::string, ScalarType>>;

/// "/points/attributes/NAME"; a '/' in NAME (legal in PLY, not in an HDF5 link) becomes '_'.
std::string attributeDataset(const std::string& name);

/// The group and one 1-D dataset of N rows per column, in the column's own type (uint8 red
/// stays uint8), in the order given. Nothing when there are no columns.
void createAttributeDatasets(StoreWriter& w, const AttributeColumns& columns, uint64_t n, const std::string& input);
/// Rows [row0, row0 + rows) of each column, from the attribute of that name in `values`.
void writeAttributeRows(StoreWriter& w, const AttributeColumns& columns, uint64_t row0, uint64_t rows,
                        const std::vector<Attribute>& values);
/// Every dataset of /points/attributes in creation order, with its stored type; empty when the
/// file has none. InputError when one has not `n` rows.
std::vector<Attribute> readAttributes(const StoreReader& r, const std::string& path, uint64_t n);

/// /mesh/faces, F x 3 int64 vertex indices (rows of /points or /mesh/vertices). Nothing for F = 0.
void writeMeshFaces(StoreWriter& w, const std::vector<Triangle>& faces);
/// /mesh/vertices (V x 3 float64) and /mesh/faces (F x 3 int64 vertex indices, 0 x 3 for a
/// point cloud): the input of the mesh stores (curvature, igss).
void writeMesh(StoreWriter& w, const PointSet& mesh);
/// /mesh/faces, or empty when the file has none; InputError naming the face for an index out of
/// [0, vertices).
std::vector<Triangle> readMeshFaces(const StoreReader& r, const std::string& path, uint64_t vertices);

}  // namespace mscale::io
