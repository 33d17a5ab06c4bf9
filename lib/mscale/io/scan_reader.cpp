#include "mscale/io/scan_reader.h"

#include <algorithm>
#include <cmath>

#include "mscale/core/error.h"
#include "mscale/io/byte_source.h"
#include "mscale/io/format_readers.h"

namespace mscale::io {

bool ScanReader::readSlice(uint64_t first, uint64_t end) {
  if (first > end || end > header_.records) return false;
  if (first == end) {  // an empty slice: nothing to read, from wherever the reader is
    recordEnd_ = recordIndex_;
    return true;
  }
  if (!seekRecord(first)) return false;
  recordEnd_ = end;
  return true;
}

/// Input normals as the fits take them: unit vectors, or zero for none (what mscale writes
/// for an undefined normal). A normal of another length (MeshLab's area-weighted vertex
/// normals) is made unit; one that is NaN or infinite counts as none. A normal within 1e-3
/// of unit length is kept as it is, bit for bit.
void ScanReader::normaliseNormal(float* n) {
  const double len2 = double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2];
  if (len2 == 0) {
    ++normalsNone_;
    return;
  }
  if (std::fabs(std::sqrt(len2) - 1) <= 1e-3) return;
  if (!std::isfinite(len2)) {
    n[0] = n[1] = n[2] = 0;
    ++normalsDropped_;
    ++normalsNone_;
    return;
  }
  const double f = 1 / std::sqrt(len2);
  for (int k = 0; k < 3; ++k) n[k] = float(n[k] * f);
  ++normalsMadeUnit_;
}

size_t ScanReader::read(PointSet& chunk, size_t maxPoints) {
  chunk.clearPoints();
  chunk.attributes.resize(header_.attributes.size());
  for (size_t a = 0; a < header_.attributes.size(); ++a) {
    chunk.attributes[a].name = header_.attributes[a].first;
    chunk.attributes[a].type = header_.attributes[a].second;
  }
  const bool isMesh = header_.faceRecords > 0;
  while (chunk.size() < maxPoints) {
    const size_t before = chunk.size();
    const size_t want = size_t(std::min<uint64_t>(maxPoints - before, recordEnd_ - std::min(recordEnd_, recordIndex_)));
    if (want == 0) break;
    const size_t got = readRecords(chunk, want);
    if (got == 0) break;
    // Drop NaN points in place, refuse infinities; keep the order of the file.
    size_t w = before;
    for (size_t r = before; r < chunk.size(); ++r) {
      const double* p = chunk.position(r);
      const uint64_t record = recordIndex_ - (chunk.size() - r);
      if (std::isinf(p[0]) || std::isinf(p[1]) || std::isinf(p[2]))
        throw InputError(path_, "point " + std::to_string(record) + ": infinite coordinate");
      if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) {
        if (isMesh) throw InputError(path_, "vertex " + std::to_string(record) + ": NaN coordinate in a mesh");
        ++nanDropped_;
        continue;
      }
      if (chunk.hasNormals()) normaliseNormal(&chunk.normals[3 * r]);
      if (w != r) {
        std::copy_n(&chunk.positions[3 * r], 3, &chunk.positions[3 * w]);
        if (chunk.hasNormals()) std::copy_n(&chunk.normals[3 * r], 3, &chunk.normals[3 * w]);
        for (auto& a : chunk.attributes) a.values[w] = a.values[r];
      }
      ++w;
    }
    chunk.positions.resize(3 * w);
    if (chunk.hasNormals()) chunk.normals.resize(3 * w);
    for (auto& a : chunk.attributes) a.values.resize(w);
  }
  chunk.ids.resize(chunk.size());
  for (size_t i = 0; i < chunk.size(); ++i) chunk.ids[i] = nextId_ + i;
  nextId_ += chunk.size();
  return chunk.size();
}

void validateFaces(const std::string& path, const std::vector<Triangle>& faces, uint64_t vertexCount) {
  for (size_t f = 0; f < faces.size(); ++f)
    for (uint32_t v : faces[f])
      if (v >= vertexCount)
        throw InputError(path, "face " + std::to_string(f) + ": vertex index " + std::to_string(v) +
                                   " out of range (" + std::to_string(vertexCount) + " vertices)");
}

std::string lowerExtension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

std::unique_ptr<ScanReader> openScan(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == "laz")
    throw InputError(path, "LAZ (compressed LAS) is not supported; decompress it first, e.g. "
                           "'laszip -i in.laz -o out.las' or 'pdal translate in.laz out.las'");
  ByteSource probe(path);  // throws for a missing file
  if (probe.fileSize() == 0) throw InputError(path, "empty file");
  if (ext == "ply") return openPly(path);
  if (ext == "pcd") return openPcd(path);
  if (ext == "las") return openLas(path);
  if (ext == "xyz" || ext == "pts" || ext == "txt" || ext == "asc") return openXyz(path);
  if (ext == "obj") return openObj(path);
  if (ext == "off") return openOff(path);
  if (ext == "conf") return openConf(path);
  static const char* kReadable = ".ply, .pcd, .las, .xyz, .pts, .txt, .asc, .obj, .off or a scanalyze .conf";
  if (ext.empty())
    throw InputError(path, std::string("the file name has no extension, and mscale tells a scan's format by it: name "
                                       "the file ") + kReadable);
  if (ext == "h5" || ext == "hdf5")
    throw InputError(path, "an HDF5 file, not a scan: mscale's HDF5 outputs are read by `mscale scales`, `edit` and "
                           "`export`; a scan is " + std::string(kReadable));
  throw InputError(path, "unknown format '." + ext + "': mscale reads " + kReadable);
}

PointSet readScan(const std::string& path, ScanHeader* header, uint64_t* nanDropped) {
  auto reader = openScan(path);
  PointSet all, chunk;
  const size_t kChunk = 1 << 18;
  for (size_t n = reader->read(chunk, kChunk);; n = reader->read(chunk, kChunk)) {
    if (all.attributes.empty())
      for (const auto& a : chunk.attributes) all.attributes.push_back({a.name, a.type, {}});
    if (n == 0) break;
    all.positions.insert(all.positions.end(), chunk.positions.begin(), chunk.positions.end());
    all.normals.insert(all.normals.end(), chunk.normals.begin(), chunk.normals.end());
    all.ids.insert(all.ids.end(), chunk.ids.begin(), chunk.ids.end());
    for (size_t a = 0; a < all.attributes.size(); ++a)
      all.attributes[a].values.insert(all.attributes[a].values.end(), chunk.attributes[a].values.begin(),
                                      chunk.attributes[a].values.end());
  }
  all.faces = reader->readFaces();
  if (header) *header = reader->header();
  if (nanDropped) *nanDropped = reader->nanDropped();
  return all;
}

}  // namespace mscale::io
