// The state behind `mscale view` (seed 002 §5, the equalizer interface): one analysis, the rows a
// browser is shown, the regions picked and their pertinent scales, and the save of the edits.
// No HTTP here (view/server.h serves it); every method is called under the server's one lock.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mscale/core/run_context.h"
#include "mscale/multiscale/edit.h"
#include "mscale/multiscale/pertinent_scales.h"

namespace mscale::view {

struct SessionOptions {
  size_t budget = 2000000;  // points shown at most (a stride subsample above)
  std::string output;       // where saves go; "" = FILE.edited.ply beside the input, numbered
  std::string command;      // the server's command line, for the saved files' header
};

/// One edit as the page commits it: a picked region (by id), one gain per band of that region,
/// and the falloff.
struct SessionEdit {
  size_t region = 0;
  std::vector<double> gains;
  double falloff = -1;  // < 0: the coarsest scale t_0, as `mscale edit` defaults
};

struct SavedFiles {
  std::string ply, h5;  // h5 empty unless asked for
  size_t points = 0;
  double seconds = 0;
};

class Session {
 public:
  /// Opens the analysis (app::openAnalysis: InputError naming the file for anything else) and
  /// computes the pertinent scales of the whole cloud, region 0.
  /// The saves run in `context` (borrowed: it must outlive the session).
  Session(const RunContext& context, const std::string& path, SessionOptions options);

  const multiscale::Analysis& analysis() const { return a_; }
  const std::vector<uint32_t>& rows() const { return rows_; }
  /// The local frame's origin: the centre of the bounding box, subtracted from every position
  /// sent to the page so that float32 keeps sub-millimetre precision on UTM coordinates.
  const std::array<double, 3>& centre() const { return centre_; }

  /// JSON: file, points, shown, stride, levels, t, spacing, units, centre, radius (of the
  /// bounding box), falloff (t_0), fields, rgb, output.
  std::string metaJson() const;
  /// float32 rows x 3, positions minus centre().
  std::vector<float> positions() const;
  /// float32 rows x bands x 3: the band sums S_b of a region's bands (app::bandSums), from the
  /// shown rows' displacements kept in memory after the first call when they take at most 1 GiB
  /// (a region pick then reads nothing; 1M points x 30 levels take 360 MB).
  /// The last region's sums are kept: the page asks for them again when an edit is committed.
  std::vector<float> bandSums(size_t region) const;
  /// What every page asks for first, made before it asks (Server::run does it while the page
  /// loads): the displacements in memory and the whole cloud's band sums.
  void prepare() const { (void)bandSums(0); }
  /// float32 rows (rows x 3 for "rgb"): the colour field (app::levelField, app::rgbColours).
  std::vector<float> field(const std::string& name, size_t level) const;

  /// Picks a region: "sphere:x,y,z,r", "box:x0,y0,z0,x1,y1,z1" (input coordinates) or "" for the
  /// whole cloud; any other kind (ids:, ply: name files) is refused with a UsageError. Computes its
  /// pertinent scales through app::regionScales, as `mscale scales --roi` does, and returns its id.
  size_t addRegion(const std::string& spec);
  size_t regions() const { return regions_.size(); }
  /// The bands b_0..b_k of a region's pertinent scales (one gain each).
  const std::vector<multiscale::LevelRange>& bands(size_t region) const { return picked(region).scales.clusters.bands; }
  /// JSON {"id", "roi", "scales": multiscale::scalesJson}.
  std::string regionJson(size_t region) const;
  /// The figure of `mscale scales --plot` for the region, as SVG text.
  std::string figureSvg(size_t region) const;

  /// The edit requests `mscale edit --roi ROI --gains ... [--falloff W]` makes for these edits
  /// (bands detected on each region).
  std::vector<multiscale::EditRequest> requests(const std::vector<SessionEdit>& edits) const;
  /// Writes the edits (app::editSurfaces, app::writeEditPly; with h5 app::writeEditStore, for one
  /// edit) under the output name: SessionOptions::output, or FILE.edited.ply beside the input
  /// (FILE.edited-2.ply, ... when taken). No request names a path.
  SavedFiles save(const std::vector<SessionEdit>& edits, bool h5);
  /// The name the next save writes.
  std::string nextOutput() const;

 private:
  struct Picked {
    multiscale::Region region;
    multiscale::RegionScales scales;
  };
  const Picked& picked(size_t id) const;
  const RunContext& context_;
  multiscale::Analysis a_;
  SessionOptions o_;
  std::vector<uint32_t> rows_;
  std::array<double, 3> centre_{};
  double radius_ = 0;
  std::vector<std::string> fields_;
  bool rgb_ = false;
  std::vector<Picked> regions_;
  std::vector<float> beta_;  // N x L /pertinence/beta, read once: a region pick reads no file
                             // (120 MB for 1M points x 30 levels; decompressing the blocks that
                             // hold a 10k-point region took 130 ms a pick)
  mutable std::vector<float> displacement_;  // rows x L x 3, once read
  mutable bool displacementTried_ = false;
  mutable size_t summedRegion_ = SIZE_MAX;  // the region of summed_
  mutable std::vector<float> summed_;
};

}  // namespace mscale::view
