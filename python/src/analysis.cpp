// mscale.analyze, Analysis, load, pertinent_scales, Equalizer and analyze_file (seed 002).
#include <pybind11/stl.h>

#include <cmath>
#include <memory>

#include "arrays.h"
#include "bindings.h"
#include "mscale/core/error.h"
#include "mscale/io/scan_writer.h"
#include "mscale/app/analysis_store.h"
#include "mscale/app/analyze_run.h"
#include "mscale/multiscale/analyze.h"
#include "mscale/multiscale/edit.h"
#include "mscale/multiscale/equalizer.h"
#include "mscale/multiscale/pertinent_scales.h"
#include "mscale/multiscale/region.h"
#include "points.h"
#include "run.h"

namespace mscale::python {

namespace {

using multiscale::AnalysisArrays;

/// A Python Analysis: the arrays, held once; its properties are read-only views of them.
struct Analysis {
  AnalysisArrays a;
  std::string source;  // the input it was made from, for the store's provenance
  py::dict report;     // of the run that made it (empty for a loaded store)
  py::ssize_t n() const { return py::ssize_t(a.size()); }
  py::ssize_t L() const { return py::ssize_t(a.levels()); }
};

/// The run's report, as `mscale analyze` prints it: counts, spacing, scales, seconds.
py::dict reportDict(const multiscale::AnalyzeReport& rep) {
  py::dict d;
  d["points"] = rep.points;
  d["spacing"] = rep.spacing;
  d["spacing_from_bounds"] = rep.spacingFromBounds;  // under 7 points: no estimate
  d["scales"] = rep.scales;
  d["stable"] = rep.statusCounts[0], d["unstable"] = rep.statusCounts[1], d["undefined"] = rep.statusCounts[2];
  d["not_converged"] = rep.statusCounts[3], d["kept"] = rep.statusCounts[4];
  d["normals_estimated"] = rep.normalsEstimated;
  d["tiles"] = rep.engine.tiles, d["tiles_resumed"] = rep.engine.tilesResumed;
  d["compute_seconds"] = rep.engine.computeSeconds;
  d["scan_seconds"] = rep.engine.scanSeconds, d["tile_seconds"] = rep.engine.tileSeconds;
  return d;
}

multiscale::ScaleBound scaleBound(const py::handle& v, const char* what) {
  if (py::isinstance<py::str>(v)) return multiscale::ScaleBound::parse(v.cast<std::string>(), what);
  const double x = v.cast<double>();
  if (!(x > 0) || !std::isfinite(x)) throw py::value_error(std::string(what) + " must be a positive length or a string such as '2x'");
  return multiscale::ScaleBound{x, false};
}

multiscale::AnalyzeParams analyzeParams(size_t scales, const py::handle& scaleMin, const py::handle& scaleMax,
                                        bool exact, double projectionMinNeighbours, double keepBits) {
  multiscale::AnalyzeParams p;
  p.scales = scales;
  p.scaleMin = scaleBound(scaleMin, "scale_min");
  p.scaleMax = scaleBound(scaleMax, "scale_max");
  p.projectionMinNeighbours = projectionMinNeighbours;
  p.keepBits = multiscale::AnalyzeParams::checkedKeepBits(keepBits);
  p.validate();  // the CLI's checks and messages
  if (exact) p.projectionMinNeighbours = 0;
  return p;
}

std::shared_ptr<Analysis> analyze(const py::object& points, const py::object& normals, long long scalesGiven,
                                  const py::object& scaleMin, const py::object& scaleMax, bool exact,
                                  double projectionMinNeighbours, const py::object& viewpoint, long long threadsGiven,
                                  const std::string& memory, const py::object& progress, double keepBits) {
  const auto scales = nonNegative<size_t>(scalesGiven, "scales");
  const auto threads = nonNegative<unsigned>(threadsGiven, "threads");
  auto params = analyzeParams(scales, scaleMin, scaleMax, exact, projectionMinNeighbours, keepBits);
  params.normals.viewpoint = viewpointOf(viewpoint);
  PointSet p = pointSet(points, normals, "points");
  ScratchFolder scratch;
  const auto e = engineOptions(threads, memory, scratch);
  auto out = std::make_shared<Analysis>();
  out->source = "numpy arrays";
  multiscale::AnalyzeReport rep;
  runReleased(threads, progress, UsesHdf5::No, [&](const RunContext& context) {
    out->a = multiscale::analyzePoints(context, p, params, e, "the arrays", &rep);
  });
  out->report = reportDict(rep);
  return out;
}

std::shared_ptr<Analysis> load(const std::string& path) {
  const CallLock one;
  auto out = std::make_shared<Analysis>();
  py::gil_scoped_release release;
  out->a = app::loadAnalysis(path);
  out->source = path;
  return out;
}

multiscale::Region region(const py::handle& roi, size_t n) {
  if (roi.is_none()) return multiscale::Region::parse("");
  if (py::isinstance<py::str>(roi)) return multiscale::Region::parse(roi.cast<std::string>());
  if (py::isinstance<py::tuple>(roi) || py::isinstance<py::list>(roi)) {
    const auto t = roi.cast<py::sequence>();
    if (t.size() == 0 || !py::isinstance<py::str>(t[0]))
      throw py::value_error("roi: expected ('sphere', x, y, z, r) or ('box', x0, y0, z0, x1, y1, z1)");
    std::string spec = t[0].cast<std::string>() + ":";
    for (size_t i = 1; i < t.size(); ++i) {
      char v[40];
      std::snprintf(v, sizeof v, "%.17g", t[i].cast<double>());
      spec += (i > 1 ? "," : "") + std::string(v);
    }
    return multiscale::Region::parse(spec);
  }
  auto mask = py::array::ensure(roi);
  if (!mask || mask.dtype().kind() != 'b' || mask.ndim() != 1 || size_t(mask.shape(0)) != n)
    throw py::value_error("roi: expected None, a bool mask of " + std::to_string(n) +
                          " points, ('sphere', x, y, z, r) or ('box', x0, y0, z0, x1, y1, z1)");
  const auto m = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(mask);
  std::vector<uint32_t> members;
  for (size_t i = 0; i < n; ++i)
    if (m.data()[i]) members.push_back(uint32_t(i));
  return multiscale::Region::ofMembers(std::move(members), "the mask");
}

py::object band(const multiscale::LevelRange& b) {
  return b.empty() ? py::object(py::none()) : py::object(py::make_tuple(b.first, b.last));
}

py::dict pertinentScales(const Analysis& an, const py::object& roi, int kMax, const py::object& seedGiven) {
  const auto seed = unsigned64(seedGiven, "seed");
  if (kMax < 1 || kMax > 20) throw py::value_error("k_max must be in [1, 20]");
  const AnalysisArrays& a = an.a;
  const auto reg = region(roi, a.size());
  multiscale::ScaleClusterParams params;
  params.kMax = kMax;
  params.seed = seed;
  multiscale::RegionScales r;
  {
    py::gil_scoped_release release;
    auto res = reg.resolve(a.points.positions.data(), a.size());
    if (res.members.empty()) throw UsageError("roi " + reg.describe() + ": the region holds no point");
    auto beta = multiscale::accumulatePertinence(a.beta.data(), a.levels(), res.members);
    r = multiscale::clusterRegion(a.t, std::move(res.members), std::move(beta), params);
  }
  const auto& c = r.clusters;
  py::dict d;
  d["k"] = c.k;
  d["scales"] = owned(std::vector<double>(c.centres), {py::ssize_t(c.centres.size())});
  py::list bands;
  for (const auto& b : c.bands) bands.append(band(b));
  d["bands"] = bands;
  d["alpha"] = owned(std::vector<double>(c.alpha), {py::ssize_t(c.alpha.size())});
  d["s"] = owned(std::vector<double>(c.s), {py::ssize_t(c.s.size())});
  d["pham"] = owned(std::vector<double>(c.pham), {py::ssize_t(c.pham.size())});
  d["cluster"] = owned(std::vector<int>(c.cluster), {py::ssize_t(c.cluster.size())});
  d["beta"] = owned(std::move(r.beta), {an.L()});
  d["members"] = owned(std::move(r.members), {py::ssize_t(r.regionPoints)});
  d["region"] = reg.describe();
  return d;
}

std::vector<multiscale::LevelRange> levelRanges(const py::handle& bands, size_t L) {
  std::vector<multiscale::LevelRange> out;
  for (const auto& b : bands.cast<py::sequence>()) {
    if (b.is_none()) {
      out.push_back({});
      continue;
    }
    const auto fl = b.cast<std::pair<int, int>>();
    if (fl.first < 0 || fl.second < fl.first || size_t(fl.second) >= L)
      throw py::value_error("bands: (" + std::to_string(fl.first) + ", " + std::to_string(fl.second) +
                            ") is not a level range within the " + std::to_string(L) + " levels");
    out.push_back({fl.first, fl.second});
  }
  return out;
}

/// The Python Equalizer: the bands of an analysis summed once, applied at interactive speed.
struct PyEqualizer {
  PyEqualizer(std::shared_ptr<Analysis> an, const py::object& bands)
      : analysis(std::move(an)), ranges(levelRanges(bands, analysis->a.levels())) {
    for (const auto& b : ranges)
      if (!b.empty()) steered.push_back(b);
    py::gil_scoped_release release;
    eq = std::make_unique<multiscale::Equalizer>(analysis->a.points.positions, analysis->a.displacement,
                                                 analysis->a.levels(), steered);
  }

  py::array_t<double> apply(const std::vector<double>& gains, const py::object& roi, const py::object& falloff) const {
    if (gains.size() != ranges.size())
      throw py::value_error(std::to_string(gains.size()) + (gains.size() == 1 ? " gain for " : " gains for ") +
                            std::to_string(ranges.size()) + (ranges.size() == 1 ? " band" : " bands") +
                            " (give one gain per band)");
    // As the CLI's --gains (a list of numbers): NaN or infinite gains are refused, not applied.
    for (size_t b = 0; b < gains.size(); ++b)
      if (!std::isfinite(gains[b]))
        throw py::value_error("gain " + std::to_string(b) + " (band b_" + std::to_string(b) + ") is not a finite number");
    std::vector<double> g;
    for (size_t b = 0; b < ranges.size(); ++b)  // empty bands steer no level
      if (!ranges[b].empty()) g.push_back(gains[b]);
    const AnalysisArrays& a = analysis->a;
    const auto reg = region(roi, a.size());
    if (!falloff.is_none() && roi.is_none()) throw py::value_error("falloff needs roi");
    const double w = falloff.is_none() ? a.t.front() : falloff.cast<double>();
    if (!(w >= 0) || !std::isfinite(w)) throw py::value_error("falloff must be a finite number >= 0");
    std::vector<double> out;
    {
      py::gil_scoped_release release;
      const bool whole = reg.kind() == multiscale::Region::Kind::Whole;
      const auto weights = whole ? std::vector<float>() : multiscale::editWeights(reg, a.points.positions.data(), a.size(), w);
      eq->apply(g, whole ? nullptr : weights.data(), out);
    }
    return owned(std::move(out), {analysis->n(), 3});
  }

  std::shared_ptr<Analysis> analysis;
  std::vector<multiscale::LevelRange> ranges, steered;
  std::unique_ptr<multiscale::Equalizer> eq;
};

py::dict analyzeFile(const std::string& input, const std::string& output, long long scalesGiven,
                     const py::object& scaleMin, const py::object& scaleMax, bool exact, double projectionMinNeighbours,
                     long long threadsGiven, const std::string& memory, bool resume, const py::object& progress,
                     double keepBits) {
  const auto scales = nonNegative<size_t>(scalesGiven, "scales");
  const auto threads = nonNegative<unsigned>(threadsGiven, "threads");
  const auto params = analyzeParams(scales, scaleMin, scaleMax, exact, projectionMinNeighbours, keepBits);
  if (output.size() < 3 || output.substr(output.size() - 3) != ".h5") throw py::value_error("the output must be a .h5 file");
  if (threads > 1024) throw py::value_error("threads must be between 0 and 1024");
  io::refuseInputAsOutput("output", output, {input});
  engine::EngineOptions e;
  e.memoryBytes = engine::parseMemoryBudget(memory, "memory");
  e.resume = resume;
  e.workDir = output + ".work";
  const std::string command = "python: mscale.analyze_file('" + input + "', '" + output + "')";
  multiscale::AnalyzeReport rep;
  runReleased(threads, progress, UsesHdf5::Yes, [&](const RunContext& context) {
    rep = app::runAnalyze(context, input, output, params, e, command);
  });
  return reportDict(rep);
}

}  // namespace

void bindAnalysis(py::module_& m) {
  py::class_<Analysis, std::shared_ptr<Analysis>>(m, "Analysis", R"(A multi-scale analysis (seed 002 §3-§4.2) in memory:
the arrays of an `mscale analyze` store, as read-only numpy views (N points, L scales,
index 0 the coarsest). Lengths are in the input's units.)")
      .def_property_readonly("t", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.t, {a.L()}, s); },
                             "(L,) float64: scales t_l, coarsest first (/scales/t)")
      .def_property_readonly("spacing", [](const Analysis& a) { return a.a.spacing; }, "the estimated point spacing")
      .def_property_readonly("points", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.points.positions, {a.n(), 3}, s); },
                             "(N, 3) float64: the input positions P^L (/points/position)")
      .def_property_readonly("normals", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.points.normals, {a.n(), 3}, s); },
                             "(N, 3) float32: unit normals, given or estimated (/points/normal)")
      .def_property_readonly("base", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.base, {a.n(), 3}, s); },
                             "(N, 3) float64: P^0, the coarsest level (/multiscale/base)")
      .def_property_readonly("displacement", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.displacement, {a.n(), a.L(), 3}, s); },
                             "(N, L, 3) float32: D^l = P^{l+1} - P^l (/multiscale/displacement)")
      .def_property_readonly("eta", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.eta, {a.n(), a.L(), 3}, s); },
                             "(N, L, 3) float32: GLS unit normal eta (/gls/eta); NaN where undefined")
      .def_property_readonly("tau", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.tau, {a.n(), a.L()}, s); },
                             "(N, L) float32: GLS offset tau, input units (/gls/tau); NaN where undefined")
      .def_property_readonly("kappa", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.kappa, {a.n(), a.L()}, s); },
                             "(N, L) float32: GLS curvature kappa, 1/input units (/gls/kappa); NaN where undefined")
      .def_property_readonly("variation", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.variation, {a.n(), a.L()}, s); },
                             "(N, L) float32: geometric variation nu, Eq. 4 (/gls/variation); NaN where undefined")
      .def_property_readonly("beta", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.beta, {a.n(), a.L()}, s); },
                             "(N, L) float32: pertinence beta, §4.2 (/pertinence/beta)")
      .def_property_readonly("status", [](py::object s) { auto& a = s.cast<Analysis&>(); return view(a.a.status, {a.n(), a.L()}, s); },
                             "(N, L) uint8: bits 0-1 fit status (0 stable, 1 unstable, 2 undefined); 4 projection not "
                             "converged; 8 left the support; 16 no fit (/gls/status)")
      .def_property_readonly("normal_status", [](py::object s) -> py::object {
             auto& a = s.cast<Analysis&>();
             if (a.a.normalStatus.empty()) return py::none();
             return view(a.a.normalStatus, {a.n()}, s);
           }, "(N,) uint8 or None: status of the normals this analysis estimated (/points/normal_status)")
      .def_property_readonly("report", [](const Analysis& a) { return a.report; },
                             "the run's counts and seconds (as analyze_file returns them); empty when loaded")
      .def("__len__", [](const Analysis& a) { return a.a.size(); })
      .def("__repr__", [](const Analysis& a) {
        return "<mscale.Analysis of " + std::to_string(a.a.size()) + " points x " + std::to_string(a.a.levels()) +
               " scales, from " + a.source + ">";
      })
      .def("save", [](const Analysis& a, const std::string& path) {
             const CallLock one;
             io::requireExtension("path", path, ".h5", "an HDF5 store");
             py::gil_scoped_release release;
             app::saveAnalysis(path, a.a, io::StoreInfo{"python: mscale.Analysis.save('" + path + "')", a.a.config, a.source, 0});
           }, py::arg("path"), "Writes the store `mscale analyze` writes (the same datasets, names and types).");
  m.def("_analyze", &analyze, py::arg("points"), py::arg("normals"), py::arg("scales"), py::arg("scale_min"),
        py::arg("scale_max"), py::arg("exact"), py::arg("projection_min_neighbours"), py::arg("viewpoint"),
        py::arg("threads"), py::arg("memory"), py::arg("progress"), py::arg("keep_bits"));
  m.def("load", &load, py::arg("path"), "Reads an `mscale analyze` store (or one Analysis.save wrote) whole.");
  m.def("_pertinent_scales", &pertinentScales, py::arg("analysis"), py::arg("roi"), py::arg("k_max"), py::arg("seed"));
  py::class_<PyEqualizer>(m, "Equalizer", R"(Equalizer editing (seed 002 §5, Eq. 3): P(a) = P^L + sum_l (a_l - 1) D^l,
one gain per band of levels; gains of 1 give the input back bit for bit.)")
      .def(py::init<std::shared_ptr<Analysis>, const py::object&>(), py::arg("analysis").none(false), py::arg("bands"),
           "bands: a list of (first, last) level ranges or None (an empty band), e.g. pertinent_scales(a).bands")
      .def("apply", &PyEqualizer::apply, py::arg("gains"), py::arg("roi") = py::none(), py::arg("falloff") = py::none(),
           R"((N, 3) float64: the edited points for one gain per band. roi: as pertinent_scales; the edit
fades to nothing over `falloff` (input units; default the coarsest scale) outside it.)")
      .def_property_readonly("bands", [](const PyEqualizer& e) {
        py::list l;
        for (const auto& b : e.ranges) l.append(band(b));
        return l;
      });
  m.def("_analyze_file", &analyzeFile, py::arg("input"), py::arg("output"), py::arg("scales"), py::arg("scale_min"),
        py::arg("scale_max"), py::arg("exact"), py::arg("projection_min_neighbours"), py::arg("threads"),
        py::arg("memory"), py::arg("resume"), py::arg("progress"), py::arg("keep_bits"));
}

}  // namespace mscale::python
