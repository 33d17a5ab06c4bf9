#include "mscale/app/normals_run.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"
#include "mscale/fit/normal_orientation.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/scan_writer.h"
#include "mscale/io/store_attributes.h"
#include "mscale/io/store_layout.h"

namespace mscale::app {

using fit::CellOrienter;
using fit::FitStatus;
using fit::NormalParams;
using fit::NormalRecord;
using fit::NormalStage;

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
      io::createDataset(*store_, io::layout::kPosition, {n, 3});
      io::createDataset(*store_, io::layout::kNormal, {n, 3});
      io::createDataset(*store_, io::layout::kNormalStatus, {n});
      io::createAttributeDatasets(*store_, columns_, n, s.input);
      io::writeMeshFaces(*store_, faces);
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
      store_->writeRows(io::layout::kPosition.path, row_, n, pts.positions.data());
      store_->writeRows(io::layout::kNormal.path, row_, n, normals.data());
      store_->writeRows(io::layout::kNormalStatus.path, row_, n, status.data());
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

static NormalReport runInArena(const RunContext& context, const std::string& input, const std::string& output,
                               const NormalParams& params, const engine::EngineOptions& eopt,
                               const std::string& commandLine, const std::vector<std::string>& comments) {
  params.validate();
  io::checkWritable(output);
  engine::Job job(context, input, eopt);
  const engine::ScanSummary& s = job.scan();
  NormalStage stage(params);
  stage.configure(s);
  const NormalParams& p = stage.params();
  NormalReport rep;
  rep.points = s.points;
  rep.spacing = s.spacing;
  rep.spacingFromBounds = s.spacingFromBounds;
  rep.support = stage.support();
  // The values used: in k-NN mode max_radius is the support actually applied (0 meant
  // max_radius_spacings times the estimated spacing), so the echo re-runs the same job.
  NormalParams used = p;
  used.maxRadius = p.radius > 0 ? 0.0 : stage.support();
  std::string configText = used.toToml() + "# spacing (estimated) = " + exactNumber(s.spacing) + "\n";
  if (p.viewpoint)
    configText += "# viewpoint = " + exactNumber((*p.viewpoint)[0]) + ", " + exactNumber((*p.viewpoint)[1]) + ", " +
                  exactNumber((*p.viewpoint)[2]) + "\n";
  char method[256];
  if (p.radius > 0) std::snprintf(method, sizeof method, "normals: PCA of the neighbours within radius %.9g", p.radius);
  else
    std::snprintf(method, sizeof method, "normals: PCA of the %u nearest within max_radius %.9g (spacing %.9g)", p.k,
                  stage.support(), s.spacing);
  if (!job.writesOutput()) {  // another rank of a distributed run computes its tiles; rank 0 writes
    if (!(s.header.hasNormals && !p.recompute)) job.run(stage), rep.engine = job.stats();
    job.finish();
    return rep;
  }
  auto writeStart = std::chrono::steady_clock::now();
  // A failed write (disk full, a size limit) after tiles were computed keeps them: say so.
  try {
    std::vector<std::string> headerComments = {method};
    headerComments.insert(headerComments.end(), comments.begin(), comments.end());
    NormalsOutput out(output, s, job.faces(), commandLine, configText, headerComments);
    const bool keep = s.header.hasNormals && !p.recompute;
    const size_t chunk = 1 << 16;
    std::vector<float> normals;
    std::vector<uint8_t> status;
    if (keep) {
      rep.orientation = "input";
      job.forEachChunk(chunk, [&](const PointSet& pts, const unsigned char*) {
        // A zero normal is the input's "none" (the reader made every other one unit).
        status.resize(pts.size());
        for (size_t i = 0; i < pts.size(); ++i) {
          const float* n = &pts.normals[3 * i];
          const bool none = n[0] == 0 && n[1] == 0 && n[2] == 0;
          status[i] = uint8_t(none ? FitStatus::Undefined : FitStatus::Stable);
          none ? ++rep.undefined : ++rep.kept;
        }
        out.write(pts, pts.normals, status);
      });
    } else {
      job.run(stage);
      rep.engine = job.stats();
      auto unpack = [&](const PointSet& pts, const unsigned char* rec) {
        normals.resize(3 * pts.size());
        status.resize(pts.size());
        tbb::parallel_for(tbb::blocked_range<size_t>(0, pts.size(), 8192), [&](const tbb::blocked_range<size_t>& r) {
          for (size_t i = r.begin(); i < r.end(); ++i) {
            NormalRecord record;
            std::memcpy(&record, rec + i * sizeof record, sizeof record);
            std::memcpy(&normals[3 * i], record.normal, 12);
            status[i] = record.status;
          }
        });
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
        if (orient) orient->orient(pts.positions.data(), normals.data(), pts.size());
        for (size_t i = 0; i < pts.size(); ++i) {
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

engine::PlanFigures planNormals(const RunContext& context, const std::string& input, const NormalParams& params,
                               const engine::EngineOptions& eopt, int ranks) {
  params.validate();
  NormalStage stage(params);
  return engine::planRun(context, input, eopt, stage, ranks);
}

NormalReport runNormals(const RunContext& context, const std::string& input, const std::string& output,
                        const NormalParams& params, const engine::EngineOptions& eopt, const std::string& commandLine,
                        const std::vector<std::string>& comments) {
  engine::EngineOptions e = eopt;
  if (e.workDir.empty()) e.workDir = output + ".work";  // the CLI's folder
  // The whole run in the arena: the writer's compression tasks too, not only the engine's passes.
  return context.run([&] { return runInArena(context, input, output, params, e, commandLine, comments); });
}

}  // namespace mscale::app
