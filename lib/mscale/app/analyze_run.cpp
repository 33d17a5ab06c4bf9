#include "mscale/app/analyze_run.h"

#include <sys/stat.h>

#include <chrono>
#include <cstring>
#include <filesystem>

#include "mscale/app/analysis_store.h"
#include "mscale/app/normals_run.h"
#include "mscale/core/error.h"
#include "mscale/io/scan_reader.h"
#include "mscale/io/scan_writer.h"
#include "mscale/io/store_attributes.h"

namespace mscale::app {

/// The comment of analyze's normals pass that names the file it read, by device and inode: a
/// --resume holds it against the input, however either is spelled or wherever the folder moved.
const char* const kPassOf = "normals pass of file ";

static std::string fileIdOf(const std::string& path) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) return "";
  return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

/// --resume reuses OUT.normals.ply only if it holds the normals of this input; another input
/// would otherwise be analysed with the interrupted run's points. A pass without the identity
/// comment (an older mscale's, or `mscale normals` run by hand) is held to the path its header
/// names (NormalsOutput's "mscale normals of PATH").
static void checkNormalsPassOf(const std::string& input, const std::string& withNormals) {
  const std::string tag = "mscale normals of ";
  std::string madeFrom, id;
  const auto pass = io::openScan(withNormals);
  for (const std::string& c : pass->header().comments) {
    if (c.rfind(tag, 0) == 0) madeFrom = c.substr(tag.size());
    if (c.rfind(kPassOf, 0) == 0) id = c.substr(std::strlen(kPassOf));
  }
  std::error_code ec;
  const bool same = !id.empty() ? id == fileIdOf(input)
                                : !madeFrom.empty() && std::filesystem::equivalent(madeFrom, input, ec);
  if (!same)
    throw UsageError("--resume: " + withNormals + " holds the normals of " + (madeFrom.empty() ? "another run" : madeFrom) +
                     ", not of " + input + ": rerun without --resume to start afresh (nothing was removed)");
}

static multiscale::AnalyzeReport runInArena(const RunContext& context, const std::string& input,
                                            const std::string& output, const multiscale::AnalyzeParams& params,
                                            const engine::EngineOptions& eopt, const std::string& commandLine) {
  io::checkWritable(output);
  multiscale::AnalyzeReport rep;
  std::string source = input;
  const std::string withNormals = output + ".normals.ply";
  bool madeNormals = false;
  {
    // Inputs without normals get them from the normals stage first (kept for --resume).
    auto reader = io::openScan(input);
    if (!reader->header().hasNormals) {
      const bool resumeNormals = eopt.resume && std::filesystem::exists(withNormals);
      struct stat in{}, nr{};
      if (resumeNormals && ::stat(input.c_str(), &in) == 0 && ::stat(withNormals.c_str(), &nr) == 0 &&
          (in.st_mtim.tv_sec > nr.st_mtim.tv_sec ||
           (in.st_mtim.tv_sec == nr.st_mtim.tv_sec && in.st_mtim.tv_nsec > nr.st_mtim.tv_nsec)))
        throw UsageError("--resume: " + input + " changed after the normals pass " + withNormals +
                         " of the interrupted run; rerun without --resume to start afresh (nothing was removed)");
      if (resumeNormals) {
        checkNormalsPassOf(input, withNormals);
      } else {
        madeNormals = true;
        engine::EngineOptions n = eopt;
        n.workDir = withNormals + ".work";
        fit::NormalParams np = params.normals;
        np.recompute = true;
        runNormals(context, input, withNormals, np, n, commandLine + " [normals pass]", {kPassOf + fileIdOf(input)});
      }
      source = withNormals;
      rep.normalsEstimated = true;
    }
  }
  engine::Job job(context, source, eopt);
  const engine::ScanSummary& s = job.scan();
  multiscale::AnalyzeStage stage(params);
  stage.setNormalsEstimated(rep.normalsEstimated);
  try {
    stage.configure(s);
  } catch (const Error& e) {
    // Scale bounds of two kinds (a length, a multiple of the spacing) compare only now, and the
    // normals are counted only now: a normals pass made for a refused run must not stay
    // behind looking complete.
    if (e.exitCode() == 2 && madeNormals) std::filesystem::remove(withNormals);
    throw;
  }
  rep.points = s.points;
  rep.spacing = s.spacing;
  rep.spacingFromBounds = s.spacingFromBounds;
  rep.scales = stage.scales();
  const std::string config = multiscale::analyzeConfigText(params, stage.scales(), s.spacing);
  job.run(stage);
  rep.engine = job.stats();
  io::AttributeColumns columns;
  bool normalStatus = false;
  for (const auto& a : s.header.attributes) {
    if (rep.normalsEstimated && a.first == "normal_status") normalStatus = true;
    else columns.push_back(a);
  }
  // Every rank runs the writer: rank 0 writes the store, the others compress their share of
  // its chunks (engine::Job::chunkShare).
  auto writeStore = [&] {
    AnalysisStoreWriter out(output, io::StoreInfo{commandLine, config, input, s.points}, stage.scales(), s.spacing,
                            columns, normalStatus, job.faces(), params.keepBits, job.chunkShare());
    const size_t L = stage.scales().size();
    multiscale::AnalysisArrays block;
    job.forEachChunk(
        1 << 14,
        [&](const PointSet& pts, const unsigned char* rec) {
          block.resize(pts.size(), L);
          block.points.attributes = pts.attributes;
          if (normalStatus) block.normalStatus.resize(pts.size());
          multiscale::copyPointRows(pts, 0, normalStatus, block);
          multiscale::decodeAnalyzeRecords(rec, pts.size(), L, 0, block, rep);
          out.write(block);
        },
        out.rowsToWrite());
    out.commit();
  };
  if (!job.writesOutput()) {
    job.writeShard(writeStore);
    job.finish();
    return rep;
  }
  const auto writeStart = std::chrono::steady_clock::now();
  try {
    writeStore();
  } catch (const IoError& e) {
    engine::rethrowKeepingTiles(job, e);  // disk full or a size limit: --resume only writes again
  }
  rep.writeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - writeStart).count();
  job.finish();
  if (rep.normalsEstimated) std::filesystem::remove(output + ".normals.ply");
  return rep;
}

engine::PlanFigures planAnalyze(const RunContext& context, const std::string& input,
                                const multiscale::AnalyzeParams& params, const engine::EngineOptions& eopt, int ranks) {
  multiscale::AnalyzeStage stage(params);
  return engine::planRun(context, input, eopt, stage, ranks);
}

multiscale::AnalyzeReport runAnalyze(const RunContext& context, const std::string& input, const std::string& output,
                                     const multiscale::AnalyzeParams& params, const engine::EngineOptions& eopt,
                                     const std::string& commandLine) {
  engine::EngineOptions e = eopt;
  if (e.workDir.empty()) e.workDir = output + ".work";  // the CLI's folder
  // The whole run in the arena: the writer's compression tasks too, not only the engine's passes.
  return context.run([&] { return runInArena(context, input, output, params, e, commandLine); });
}

}  // namespace mscale::app
