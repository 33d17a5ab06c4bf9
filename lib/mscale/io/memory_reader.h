// A ScanReader over points already in memory: how a library caller (Python, C++) hands its
// arrays to the streaming engine, which then runs exactly as on a file.
#pragma once
#include <memory>
#include <string>

#include "mscale/io/scan_reader.h"

namespace mscale::io {

/// Reads `points` (borrowed: it must outlive the reader) in chunks, under the name `name` in
/// messages ("the arrays", say). Positions, normals, attributes and faces come back as they
/// are; ids are renumbered 0..N-1 like every reader's. The base class drops NaN points, which
/// would shift rows against the caller's arrays: callers refuse them first (requireFinite).
std::unique_ptr<ScanReader> readMemory(const PointSet& points, const std::string& name);
std::unique_ptr<ScanReader> readMemory(const PointSet&& points, const std::string& name) = delete;  // would dangle

/// InputError naming `name` and the first point with a NaN or infinite coordinate, and for a
/// face index out of range; UsageError when normals or attributes have not one row per point.
void validatePointSet(const PointSet& points, const std::string& name);

}  // namespace mscale::io
