#include "mscale/fit/normals.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "mscale/core/error.h"
#include "mscale/core/progress.h"
#include "mscale/fit/normal_orientation.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_writer.h"
#include "mscale/io/store_attributes.h"

namespace mscale::fit {

void NormalStage::configure(const engine::ScanSummary& s) {
  if (p_.radius > 0) support_ = p_.radius;
  else support_ = p_.maxRadius > 0 ? p_.maxRadius : p_.maxRadiusSpacings * s.spacing;
  if (!p_.viewpoint && s.header.viewpoint) p_.viewpoint = s.header.viewpoint;
}

engine::StageNeeds NormalStage::needs() const { return {engine::StageNeeds::Kind::Neighbourhood, support_}; }

std::string NormalStage::signature() const { return p_.signature(support_); }

/// The per-point kernel shared by the engine stage and the in-core path.
static NormalRecord normalRecord(const spatial::KdTree& tree, const double* xyz, size_t i, const NormalParams& p,
                                 double support, std::vector<spatial::Neighbor>& nb) {
  const double* q = xyz + 3 * i;
  if (p.radius > 0) tree.radius(q, p.radius, nb);
  else tree.knn(q, p.k, support, nb);
  const PcaNormal fit = pcaNormal(xyz, q, nb, p.radius > 0 ? 0 : p.k);
  NormalRecord r{};
  std::memcpy(r.normal, fit.normal, sizeof r.normal);
  r.status = uint8_t(fit.status);
  if (p.viewpoint && fit.status != FitStatus::Undefined) {
    const auto& v = *p.viewpoint;
    const double d = (v[0] - q[0]) * r.normal[0] + (v[1] - q[1]) * r.normal[1] + (v[2] - q[2]) * r.normal[2];
    if (d < 0)
      for (float& c : r.normal) c = -c;
  }
  return r;
}

void NormalStage::computeRange(const engine::TileView& tile, const engine::TileRecords& out) const {
  std::vector<spatial::Neighbor> nb;
  for (size_t i = out.begin(); i < out.end(); ++i)
    out.store(i, normalRecord(tile.tree, tile.points.positions.data(), i, p_, support_, nb));
}

static bool wantsMst(const NormalParams& p) { return !p.viewpoint && p.cellSpacings > 0; }

NormalResult estimateNormals(const PointSet& points, const NormalParams& params, double spacing, const Bounds3& bounds) {
  engine::ScanSummary s;
  s.spacing = spacing;
  NormalStage stage(params);
  stage.configure(s);
  const NormalParams& p = stage.params();
  spatial::KdTree tree(points.positions.data(), points.ids.empty() ? nullptr : points.ids.data(), points.size());
  NormalResult res;
  res.normals.resize(3 * points.size());
  res.status.resize(points.size());
  // Queries in tree order for cache locality; each point's result is independent of order.
  const auto& order = tree.treeOrder();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    checkInterrupt();
    std::vector<spatial::Neighbor> nb;
    for (size_t j = r.begin(); j < r.end(); ++j) {
      const size_t i = order[j];
      const NormalRecord rec = normalRecord(tree, points.positions.data(), i, p, stage.support(), nb);
      std::memcpy(&res.normals[3 * i], rec.normal, 12);
      res.status[i] = rec.status;
    }
  });
  if (wantsMst(p)) {
    CellOrienter orient(bounds.min, p.cellSpacings * spacing);
    orient.add(points.positions.data(), res.normals.data(), points.size());
    orient.solve();
    for (size_t i = 0; i < points.size(); ++i) {
      const float s = orient.sign(points.position(i), &res.normals[3 * i]);
      for (int k = 0; k < 3; ++k) res.normals[3 * i + size_t(k)] *= s;
    }
  }
  return res;
}

namespace {

/// The one serial writer of a normals run: HDF5 store or PLY, by extension. The input's
/// attributes and faces go along; an input attribute named like one this run writes
/// (normal_status) is replaced by the new value.
class NormalsOutput {
 public:
  NormalsOutput(const std::string& path, const engine::ScanSummary& s, const std::vector<Triangle>& faces,
                const std::string& command, const std::string& config, const std::vector<std::string>& comments)
      : faces_(faces) {
    const uint64_t n = s.points;
    for (const auto& a : s.header.attributes)
      if (a.first != "normal_status") columns_.push_back(a);
    const bool h5 = path.size() > 3 && (path.substr(path.size() - 3) == ".h5" || path.substr(path.size() - 5) == ".hdf5");
    if (h5) {
      io::StoreInfo info{command, config, s.input, n};
      store_ = std::make_unique<io::StoreWriter>(path, info);
      store_->createDataset("/points/position", io::H5Type::Float64, {n, 3}, "input positions", "input units");
      store_->createDataset("/points/normal", io::H5Type::Float32, {n, 3}, "unit normals, given or estimated");
      store_->createDataset("/points/normal_status", io::H5Type::UInt8, {n},
                            "normal fit status: 0 stable, 1 unstable (fewer neighbours than asked), 2 undefined");
      io::createAttributeDatasets(*store_, columns_, n, s.input);
      io::writeMeshFaces(*store_, faces, "input mesh triangles (indices of /points rows)");
    } else if (path.size() > 4 && path.substr(path.size() - 4) == ".ply") {
      atomic_ = std::make_unique<io::AtomicFile>(path);
      io::ScanLayout l;
      l.points = n;
      l.faces = faces.size();
      l.normals = true;
      l.attributes = {{"normal_status", ScalarType::UInt8}};
      l.attributes.insert(l.attributes.end(), columns_.begin(), columns_.end());
      l.comments = {"mscale normals of " + s.input, "command: " + command};
      l.comments.insert(l.comments.end(), comments.begin(), comments.end());
      ply_ = io::createPlyWriter(atomic_->tempPath(), l);
    } else {
      throw UsageError(path + ": the output must end in .h5 or .ply");
    }
  }

  void write(const PointSet& pts, const std::vector<float>& normals, const std::vector<uint8_t>& status) {
    const uint64_t n = pts.size();
    if (store_) {
      store_->writeRows("/points/position", row_, n, pts.positions.data());
      store_->writeRows("/points/normal", row_, n, normals.data());
      store_->writeRows("/points/normal_status", row_, n, status.data());
      io::writeAttributeRows(*store_, columns_, row_, n, pts.attributes);
    } else {
      PointSet out;
      out.positions = pts.positions;
      out.normals = normals;
      out.attributes = {{"normal_status", ScalarType::UInt8, std::vector<double>(status.begin(), status.end())}};
      for (const auto& c : columns_) out.attributes.push_back(*pts.attribute(c.first));
      ply_->write(out);
    }
    row_ += n;
  }

  void commit() {
    if (store_) store_->commit();
    else {
      ply_->writeFaces(faces_);
      ply_->close();
      atomic_->commit();
    }
  }

 private:
  const std::vector<Triangle>& faces_;
  io::AttributeColumns columns_;
  std::unique_ptr<io::StoreWriter> store_;
  std::unique_ptr<io::AtomicFile> atomic_;
  std::unique_ptr<io::ScanWriter> ply_;
  uint64_t row_ = 0;
};

}  // namespace

NormalResult normalsOfPoints(const PointSet& points, const NormalParams& params, const engine::EngineOptions& eopt,
                             const std::string& name) {
  if (params.radius < 0 || (params.radius == 0 && params.k < 3)) throw UsageError("need k >= 3 or a positive radius");
  // The job holds the thread limit (its task arena) while the in-core kernel runs.
  engine::Job job(points, name, eopt);
  const engine::ScanSummary& s = job.scan();
  NormalResult r = estimateNormals(points, params, s.spacing, s.bounds);
  job.finish();
  return r;
}

NormalReport runNormals(const std::string& input, const std::string& output, const NormalParams& params,
                        const engine::EngineOptions& eopt, const std::string& commandLine) {
  if (params.radius < 0 || (params.radius == 0 && params.k < 3))
    throw UsageError("need k >= 3 or a positive --radius");
  if (params.maxRadius < 0) throw UsageError("max_radius must be >= 0 (0: max_radius_spacings x the spacing)");
  if (params.radius > 0 && params.maxRadius > 0) throw UsageError("--radius and --max-radius exclude each other");
  io::checkWritable(output);
  engine::Job job(input, eopt);
  const engine::ScanSummary& s = job.scan();
  NormalStage stage(params);
  stage.configure(s);
  const NormalParams& p = stage.params();
  NormalReport rep;
  rep.points = s.points;
  rep.spacing = s.spacing;
  rep.support = stage.support();
  // The values used: in k-NN mode max_radius is the support actually applied (0 meant
  // max_radius_spacings times the estimated spacing), so the echo re-runs the same job.
  char config[640];
  std::snprintf(config, sizeof config,
                "[normals]\nk = %u\nradius = %.17g\nmax_radius = %.17g\nmax_radius_spacings = %.17g\n"
                "orient_cell = %.17g\nrecompute = %s\n# spacing (estimated) = %.17g\n",
                p.k, p.radius, p.radius > 0 ? 0.0 : stage.support(), p.maxRadiusSpacings, p.cellSpacings,
                p.recompute ? "true" : "false", s.spacing);
  std::string configText = config;
  if (p.viewpoint) {
    char v[128];
    std::snprintf(v, sizeof v, "# viewpoint = %.17g, %.17g, %.17g\n", (*p.viewpoint)[0], (*p.viewpoint)[1], (*p.viewpoint)[2]);
    configText += v;
  }
  char method[256];
  if (p.radius > 0) std::snprintf(method, sizeof method, "normals: PCA of the neighbours within radius %.9g", p.radius);
  else
    std::snprintf(method, sizeof method, "normals: PCA of the %u nearest within max_radius %.9g (spacing %.9g)", p.k,
                  stage.support(), s.spacing);
  auto writeStart = std::chrono::steady_clock::now();
  // A failed write (disk full, a size limit) after tiles were computed keeps them: say so.
  try {
    NormalsOutput out(output, s, job.faces(), commandLine, configText, {method});
    const bool keep = s.header.hasNormals && !p.recompute;
    const size_t chunk = 1 << 16;
    std::vector<float> normals;
    std::vector<uint8_t> status;
    if (keep) {
      rep.orientation = "input";
      job.forEachChunk(chunk, [&](const PointSet& pts, const unsigned char*) {
        status.assign(pts.size(), uint8_t(FitStatus::Stable));
        out.write(pts, pts.normals, status);
        rep.kept += pts.size();
      });
    } else {
      job.run(stage);
      rep.engine = job.stats();
      auto unpack = [&](const PointSet& pts, const unsigned char* rec) {
        normals.resize(3 * pts.size());
        status.resize(pts.size());
        for (size_t i = 0; i < pts.size(); ++i) {
          NormalRecord r;
          std::memcpy(&r, rec + i * sizeof r, sizeof r);
          std::memcpy(&normals[3 * i], r.normal, 12);
          status[i] = r.status;
        }
      };
      std::unique_ptr<CellOrienter> orient;
      const auto t0 = std::chrono::steady_clock::now();
      if (wantsMst(p)) {
        rep.orientation = "mst";
        orient = std::make_unique<CellOrienter>(s.bounds.min, p.cellSpacings * s.spacing);
        job.forEachChunk(chunk, [&](const PointSet& pts, const unsigned char* rec) {
          unpack(pts, rec);
          orient->add(pts.positions.data(), normals.data(), pts.size());
        });
        orient->solve();
        rep.orientationCells = orient->cells();
        rep.orientationComponents = orient->components();
      } else {
        rep.orientation = p.viewpoint ? "viewpoint" : "none";
      }
      const auto t1 = std::chrono::steady_clock::now();
      rep.orientSeconds = std::chrono::duration<double>(t1 - t0).count();
      writeStart = t1;
      job.forEachChunk(chunk, [&](const PointSet& pts, const unsigned char* rec) {
        unpack(pts, rec);
        for (size_t i = 0; i < pts.size(); ++i) {
          if (orient) {
            const float sg = orient->sign(pts.position(i), &normals[3 * i]);
            for (int k = 0; k < 3; ++k) normals[3 * i + size_t(k)] *= sg;
          }
          if (status[i] == 0) ++rep.stable;
          else if (status[i] == 1) ++rep.unstable;
          else ++rep.undefined;
        }
        out.write(pts, normals, status);
      });
    }
    out.commit();
  } catch (const IoError& e) {
    engine::rethrowKeepingTiles(job, e);
  }
  job.finish();
  rep.writeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - writeStart).count();
  return rep;
}

}  // namespace mscale::fit
