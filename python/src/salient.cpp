// mscale.salient (seed 001 §3-§4) and mscale.export (the CLI's `export`).
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <variant>

#include "arrays.h"
#include "bindings.h"
#include "mscale/app/export_fields.h"
#include "mscale/io/scan_writer.h"
#include "mscale/salient/pipeline.h"
#include "points.h"
#include "run.h"

namespace mscale::python {

namespace {

py::dict scaleResult(const salient::ScaleResult& s, size_t V) {
  const auto classOf = salient::featureClasses(s);
  py::list features;
  for (size_t f = 0; f < s.features.size(); ++f) {
    const salient::Feature& F = s.features[f];
    py::dict d;
    d["grade"] = F.grade;
    d["vertices"] = owned(std::vector<uint32_t>(F.vertices), {py::ssize_t(F.vertices.size())});
    d["mean_curvature"] = F.meanCurvature;
    d["concave"] = F.concave;
    d["salient"] = F.salient;
    d["class"] = classOf[f];
    features.append(d);
  }
  std::vector<double> embedding;
  for (const auto& e : s.embedding) embedding.insert(embedding.end(), e.begin(), e.end());
  std::vector<double> directions;
  for (const auto& d : s.views.directions) directions.insert(directions.end(), d.begin(), d.end());
  const auto views = py::ssize_t(s.views.directions.size());
  py::dict d;
  d["radius"] = s.radius;
  d["saliency"] = owned(std::vector<double>(s.saliency), {py::ssize_t(V)});
  d["vertex_class"] = owned(salient::vertexClasses(s, V), {py::ssize_t(V)});
  d["features"] = features;
  d["classes"] = s.classes.k;
  d["embedding"] = owned(std::move(embedding), {py::ssize_t(s.embedding.size()), 2});
  d["view_directions"] = owned(std::move(directions), {views, 3});
  d["view_score"] = owned(std::vector<double>(s.views.score), {views});
  d["view_order"] = owned(std::vector<uint32_t>(s.views.order), {views});
  return d;
}

py::dict salientOf(const py::object& vertices, const py::object& faces, const std::vector<double>& radii, bool absolute,
                   const std::string& curvature, long long viewpointsGiven, const std::string& up,
                   long long threadsGiven, const py::object& progress) {
  const auto viewpoints = nonNegative<size_t>(viewpointsGiven, "viewpoints");
  const auto threads = nonNegative<unsigned>(threadsGiven, "threads");
  if (faces.is_none()) throw py::value_error("salient needs faces: a closed triangle mesh");
  PointSet mesh = pointSet(vertices, py::none(), "vertices");
  mesh.faces = triangles(faces, mesh.size());
  salient::SalientOptions opt;
  opt.curvature.radii = radii;
  opt.curvature.normalisedRadii = !absolute;
  opt.descriptors.curvature = salient::SalientOptions::parseCurvatureFunction(curvature);
  opt.viewpoints = viewpoints;
  opt.up = salient::parseUpAxis(up);
  opt.validate();  // the CLI's checks and messages
  salient::SalientRun run;
  runReleased(threads, progress, UsesHdf5::No,
              [&](const RunContext& context) { run = salient::runSalient(context, mesh, "the arrays", opt); });
  py::list scales;
  for (const auto& s : run.scales) scales.append(scaleResult(s, mesh.size()));
  py::dict d;
  d["scales"] = scales;
  d["up"] = run.up.name();
  d["up_rule"] = run.upRule;
  return d;
}

void exportFile(const std::string& file, const std::string& output,
                const std::optional<std::variant<std::string, std::vector<std::string>>>& fields,
                std::optional<int64_t> scale) {
  app::ExportRequest q;
  if (fields) {
    q.fieldsGiven = true;
    if (const auto* one = std::get_if<std::string>(&*fields)) q.fields.push_back(*one);
    else q.fields = std::get<std::vector<std::string>>(*fields);
    // As the CLI's comma-separated list: empty names are skipped.
    q.fields.erase(std::remove(q.fields.begin(), q.fields.end(), std::string()), q.fields.end());
  }
  q.scale = scale;
  // The call as it was made: the PLY header says which fields of which scale these are.
  q.command = "python: mscale.export('" + file + "', '" + output + "'";
  if (fields) {
    q.command += ", fields=[";
    for (size_t i = 0; i < q.fields.size(); ++i) q.command += (i ? ", '" : "'") + q.fields[i] + "'";
    q.command += "]";
  }
  if (scale) q.command += ", scale=" + std::to_string(*scale);
  q.command += ")";
  io::requireExtension("output", output, ".ply", "PLY");
  runReleased(0, py::none(), UsesHdf5::Yes, [&](const RunContext&) { app::exportFields(file, output, q); });
}

}  // namespace

void bindSalient(py::module_& m) {
  m.def("_salient", &salientOf, py::arg("vertices"), py::arg("faces"), py::arg("radii"), py::arg("absolute"),
        py::arg("curvature"), py::arg("viewpoints"), py::arg("up"), py::arg("threads"), py::arg("progress"));
  m.def("export", &exportFile, py::arg("file"), py::arg("output"), py::arg("fields") = py::none(),
        py::arg("scale") = py::none(),
        R"(`mscale export FILE -o OUTPUT --field ... --scale ...`: the per-point fields of an mscale .h5
as properties of a binary PLY (written atomically) that CloudCompare and MeshLab display. fields:
a name or a list (normal, tau, beta, level, saliency, keypoints, a dataset path, ...; default:
normal when the file has normals); scale: the level, radius or saved step of N x L fields.)");
}

}  // namespace mscale::python
