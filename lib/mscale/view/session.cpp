#include "mscale/view/session.h"

#include <cstdlib>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "mscale/app/analysis_file.h"
#include "mscale/app/edit_output.h"
#include "mscale/app/view_data.h"
#include "mscale/core/bounds.h"
#include "mscale/core/error.h"
#include "mscale/core/json_writer.h"

namespace mscale::view {

namespace {
bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string quoted(const std::string& s) {
  JsonWriter j;
  j.value(s);
  return j.str();
}
}  // namespace

Session::Session(const RunContext& context, const std::string& path, SessionOptions options)
    : context_(context), a_(app::openAnalysis(path)), o_(std::move(options)) {
  rows_ = app::strideRows(a_.points(), o_.budget);
  Bounds3 box;
  for (size_t i = 0; i < a_.points(); ++i) box.extend(&a_.positions[3 * i]);
  centre_ = box.center();
  radius_ = 0.5 * box.diagonal();
  fields_ = app::levelFields(a_);
  rgb_ = !app::rgbColours(a_, {0}).empty();
  beta_ = app::readPertinence(a_);
  addRegion("");
}

std::string Session::metaJson() const {
  JsonWriter j;
  j.beginObject();
  j.key("file").value(a_.path);
  j.key("points").value((unsigned long long)a_.points());
  j.key("shown").value((unsigned long long)rows_.size());
  j.key("stride").value((unsigned long long)(rows_.size() > 1 ? rows_[1] - rows_[0] : 1));
  j.key("levels").value((unsigned long long)a_.t.size());
  j.key("t").beginArray();
  for (double t : a_.t) j.value(t);
  j.endArray();
  j.key("spacing").value(a_.spacing);
  j.key("units").value(a_.units);
  j.key("centre").beginArray();
  for (double c : centre_) j.value(c);
  j.endArray();
  j.key("radius").value(radius_);
  j.key("falloff").value(a_.t.front());
  j.key("fields").beginArray();
  for (const auto& f : fields_) j.value(f);
  j.endArray();
  j.key("rgb").value(rgb_);
  j.key("output").value(nextOutput());
  j.endObject();
  return j.str();
}

std::vector<float> Session::positions() const {
  std::vector<float> out(rows_.size() * 3);
  for (size_t k = 0; k < rows_.size(); ++k)
    for (size_t c = 0; c < 3; ++c) out[3 * k + c] = float(a_.positions[3 * size_t(rows_[k]) + c] - centre_[c]);
  return out;
}

const Session::Picked& Session::picked(size_t id) const {
  if (id >= regions_.size()) throw UsageError("no region " + std::to_string(id));
  return regions_[id];
}

std::vector<float> Session::bandSums(size_t region) const {
  const auto& bands = picked(region).scales.clusters.bands;  // refuses an unknown region first
  const size_t L = a_.t.size();
  if (!displacementTried_) {
    displacementTried_ = true;
    if (double(rows_.size()) * double(L) * 12 <= double(1ull << 30)) displacement_ = app::displacementRows(a_, rows_);
  }
  if (summedRegion_ != region) {
    summed_ = displacement_.empty() ? app::bandSums(a_, bands, rows_) : app::bandSums(displacement_, L, bands);
    summedRegion_ = region;
  }
  return summed_;
}

std::vector<float> Session::field(const std::string& name, size_t level) const {
  if (name == "rgb") {
    auto c = app::rgbColours(a_, rows_);
    if (c.empty()) throw UsageError(a_.path + " has no red, green and blue attributes");
    return c;
  }
  return app::levelField(a_, name, level, rows_);
}

size_t Session::addRegion(const std::string& spec) {
  // Only shapes: ids: and ply: regions name files, and no request may name a path.
  if (!spec.empty() && spec.rfind("sphere:", 0) != 0 && spec.rfind("box:", 0) != 0)
    throw UsageError("a region is sphere:x,y,z,r or box:x0,y0,z0,x1,y1,z1");
  Picked p{multiscale::Region::parse(spec), {}};
  p.scales = app::regionScales(a_, p.region, multiscale::ScaleClusterParams{}, &beta_);
  regions_.push_back(std::move(p));
  return regions_.size() - 1;
}

std::string Session::regionJson(size_t id) const {
  const auto& p = picked(id);
  return "{\"id\":" + std::to_string(id) + ",\"roi\":" + quoted(p.region.kind() == multiscale::Region::Kind::Whole ? "" : p.region.describe()) +
         ",\"scales\":" + multiscale::scalesJson(a_, p.scales) + "}";
}

std::string Session::figureSvg(size_t id) const {
  const auto& p = picked(id);
  // In $TMPDIR, as the other scratch files of library callers.
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/mscale-view-XXXXXX.svg";
  char* name = pattern.data();
  const int fd = ::mkstemps(name, 4);
  if (fd < 0) throw IoError(pattern, "cannot create a temporary file");
  ::close(fd);
  std::string text;
  try {
    app::writeScalesFigure(name, a_, p.scales);
    std::ifstream in(name, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  } catch (...) {
    std::remove(name);
    throw;
  }
  std::remove(name);
  return text;
}

std::vector<multiscale::EditRequest> Session::requests(const std::vector<SessionEdit>& edits) const {
  std::vector<multiscale::EditRequest> out;
  for (const auto& e : edits) {
    const auto& p = picked(e.region);
    multiscale::EditRequest q;
    q.region = p.region;
    q.bands = p.scales.clusters.bands;
    q.gains = e.gains;
    q.falloff = e.falloff < 0 ? a_.t.front() : e.falloff;
    multiscale::checkEditRequest(q, a_.t.size(), a_.path);
    out.push_back(std::move(q));
  }
  return out;
}

std::string Session::nextOutput() const {
  if (!o_.output.empty()) return o_.output;
  std::string stem = a_.path;
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0) stem.resize(stem.size() - 3);
  std::string name = stem + ".edited.ply";
  for (int k = 2; exists(name); ++k) name = stem + ".edited-" + std::to_string(k) + ".ply";
  return name;
}

SavedFiles Session::save(const std::vector<SessionEdit>& edits, bool h5) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto q = requests(edits);
  if (q.empty()) throw UsageError("no edit to save");
  if (h5 && q.size() > 1) throw UsageError("the HDF5 store records one edit; save several without it");
  SavedFiles out;
  out.ply = nextOutput();
  if (h5) out.h5 = out.ply.substr(0, out.ply.size() - 4) + ".h5";
  const auto e = app::editSurfaces(context_, a_, q);
  app::writeEditPly(out.ply, a_, app::editComments(a_, q, o_.command), e);
  if (h5) app::writeEditStore(out.h5, a_, q[0], e, o_.command);
  out.points = a_.points();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace mscale::view
