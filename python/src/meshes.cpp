// mscale.curvature (seed 001) and mscale.igss (seed 000).
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "mscale/core/progress.h"
#include "mscale/igss/saliency.h"
#include "mscale/igss/pipeline.h"
#include "mscale/mesh/surface_mesh.h"
#include "mscale/simplify/quadric_simplify.h"
#include "mscale/simplify/simplify_params.h"
#include "mscale/volume/curvature.h"
#include "points.h"
#include "run.h"

namespace mscale::python {

namespace {

PointSet meshOf(const py::object& vertices, const py::object& faces, const py::object& normals) {
  PointSet p = pointSet(vertices, normals, "vertices");
  if (!faces.is_none()) p.faces = triangles(faces, p.size());
  return p;
}

py::dict curvature(const py::object& vertices, const py::object& faces, const py::object& normals,
                   const std::vector<double>& radii, bool absolute, double voxelsPerRadius, long long threadsGiven,
                   const py::object& progress) {
  const auto threads = nonNegative<unsigned>(threadsGiven, "threads");
  const PointSet mesh = meshOf(vertices, faces, normals);
  if (mesh.faces.empty() && !mesh.hasNormals())
    throw py::value_error("curvature needs faces (a mesh) or outward normals (an oriented point cloud)");
  volume::CurvatureOptions opt;
  opt.radii = radii;
  opt.normalisedRadii = !absolute;
  opt.voxelsPerRadius = voxelsPerRadius;
  opt.validate();  // the CLI's checks and messages
  volume::CurvatureField f;
  runReleased(threads, progress, UsesHdf5::No, [&](const RunContext& context) {
    Progress bar(context, "curvature", radii.size(), "radii");
    size_t reported = 0;
    f = volume::integralInvariantCurvature(context, mesh, "the arrays", opt, [&](size_t done) {
      bar.add(done - reported);
      reported = done;
    });
  });
  const size_t V = mesh.size(), R = f.radii.size();
  std::vector<double> k1(V * R), k2(V * R), mean(V * R), gauss(V * R), d1(3 * V * R), d2(3 * V * R), nrm(3 * V * R);
  std::vector<uint8_t> status(V * R);
  for (size_t i = 0; i < V * R; ++i) {
    const auto& e = f.estimates[i];
    k1[i] = e.k1, k2[i] = e.k2, mean[i] = e.mean, gauss[i] = e.gaussian, status[i] = uint8_t(e.status);
    for (size_t k = 0; k < 3; ++k) d1[3 * i + k] = e.dir1[k], d2[3 * i + k] = e.dir2[k], nrm[3 * i + k] = e.normal[k];
  }
  const auto v = py::ssize_t(V), r = py::ssize_t(R);
  py::dict d;
  d["radii"] = owned(std::vector<double>(f.radii), {r});
  d["unit_scale"] = f.unitScale;
  d["k1"] = owned(std::move(k1), {v, r});
  d["k2"] = owned(std::move(k2), {v, r});
  d["mean"] = owned(std::move(mean), {v, r});
  d["gaussian"] = owned(std::move(gauss), {v, r});
  d["dir1"] = owned(std::move(d1), {v, r, 3});
  d["dir2"] = owned(std::move(d2), {v, r, 3});
  d["normal"] = owned(std::move(nrm), {v, r, 3});
  d["status"] = owned(std::move(status), {v, r});
  return d;
}

py::dict igss(const py::object& vertices, const py::object& faces, long long stepsGiven, double dt,
              long long saveEveryGiven, long long partitionsGiven, const std::string& scheme, double stepTolerance,
              double minT, double minResponse, long long threadsGiven, const py::object& progress) {
  const auto steps = nonNegative<size_t>(stepsGiven, "steps");
  const auto saveEvery = nonNegative<size_t>(saveEveryGiven, "save_every");
  const auto partitions = nonNegative<size_t>(partitionsGiven, "partitions");
  const auto threads = nonNegative<unsigned>(threadsGiven, "threads");
  if (faces.is_none()) throw py::value_error("igss needs faces: the scale space is of a triangle mesh");
  const PointSet mesh = meshOf(vertices, faces, py::none());
  igss::IgssOptions opt;
  opt.flow.steps = steps, opt.flow.dt = dt, opt.flow.saveEvery = saveEvery, opt.flow.partitions = partitions;
  opt.flow.scheme = igss::IgssOptions::parseScheme(scheme);
  opt.flow.stepTolerance = stepTolerance;
  opt.keypoints.minT = minT, opt.keypoints.minResponse = minResponse;
  opt.validate();  // the CLI's checks and messages
  igss::IgssRun run;
  runReleased(threads, progress, UsesHdf5::No,
              [&](const RunContext& context) { run = igss::runIgss(context, mesh, "the arrays", opt); });
  const size_t S = run.space.t.size(), V = mesh.size();
  auto stack = [&](const std::vector<std::vector<double>>& rows) {
    std::vector<double> m(S * V);
    for (size_t s = 0; s < S; ++s) std::copy(rows[s].begin(), rows[s].end(), m.begin() + s * V);
    return owned(std::move(m), {py::ssize_t(S), py::ssize_t(V)});
  };
  const size_t K = run.keypoints.size();
  std::vector<int64_t> vertex(K), scaleIndex(K);
  std::vector<double> t(K), response(K), radius(K);
  for (size_t k = 0; k < K; ++k) {
    const auto& p = run.keypoints[k];
    vertex[k] = p.vertex, scaleIndex[k] = p.scaleIndex, t[k] = p.t, response[k] = p.response, radius[k] = p.radius;
  }
  const auto k = py::ssize_t(K);
  py::dict keypoints;
  keypoints["vertex"] = owned(std::move(vertex), {k});
  keypoints["scale_index"] = owned(std::move(scaleIndex), {k});
  keypoints["t"] = owned(std::move(t), {k});
  keypoints["response"] = owned(std::move(response), {k});
  keypoints["radius"] = owned(std::move(radius), {k});
  py::dict d;
  d["t"] = owned(std::vector<double>(run.space.t), {py::ssize_t(S)});
  d["curvature"] = stack(run.space.curvature);
  d["response"] = stack(run.space.response);
  d["keypoints"] = keypoints;
  d["saliency"] = owned(std::move(run.saliency), {py::ssize_t(V)});
  d["scheme"] = run.scheme;
  return d;
}

py::tuple simplify(const py::object& vertices, const py::object& faces, long long targetFacesGiven,
                   const py::object& saliency, double lambda) {
  const auto targetFaces = nonNegative<size_t>(targetFacesGiven, "target_faces");
  const PointSet mesh = meshOf(vertices, faces, py::none());
  if (mesh.faces.empty()) throw py::value_error("simplify needs faces: a triangle mesh");
  simplify::SimplifyParams params;
  params.faces = targetFaces, params.lambda = lambda;
  if (targetFaces < 4) throw py::value_error("target_faces must be >= 4");  // 0 is no "missing --faces" here
  params.validate();  // the CLI's checks and messages
  simplify::SimplifyOptions opt;
  opt.targetFaces = params.faces;
  if (!saliency.is_none())
    opt.vertexWeights = igss::simplificationWeights(column<double>(saliency, mesh.size(), "saliency"), params.lambda);
  simplify::SimplifyResult r;
  {
    py::gil_scoped_release release;
    const mesh::SurfaceMesh m(mesh.size(), mesh.faces, "the arrays", mesh::SurfaceMesh::Isolated::Ignore);
    r = simplify::simplifyByQuadrics(mesh.positions, m, opt);
  }
  std::vector<int64_t> f(3 * r.faces.size());
  for (size_t i = 0; i < r.faces.size(); ++i)
    for (size_t k = 0; k < 3; ++k) f[3 * i + k] = r.faces[i][k];
  const auto v = py::ssize_t(r.positions.size() / 3), nf = py::ssize_t(r.faces.size());
  return py::make_tuple(owned(std::move(r.positions), {v, 3}), owned(std::move(f), {nf, 3}));
}

}  // namespace

void bindMeshes(py::module_& m) {
  m.def("simplify", &simplify, py::arg("vertices"), py::arg("faces"), py::arg("target_faces"),
        py::arg("saliency") = py::none(), py::arg("lambda_") = 100.0,
        R"(Quadric-error edge collapse (QSlim, `mscale simplify`) down to at most target_faces triangles,
each vertex quadric weighted by 1 + lambda_ S(v) / max S when a saliency (V,) is given (seed 000
Eq. 20, e.g. igss(...).saliency). Returns (vertices (V', 3) float64, faces (F', 3) int64).)");
  m.def("_curvature", &curvature, py::arg("vertices"), py::arg("faces"), py::arg("normals"), py::arg("radii"),
        py::arg("absolute"), py::arg("voxels_per_radius"), py::arg("threads"), py::arg("progress"));
  m.def("_igss", &igss, py::arg("vertices"), py::arg("faces"), py::arg("steps"), py::arg("dt"), py::arg("save_every"),
        py::arg("partitions"), py::arg("scheme"), py::arg("step_tolerance"), py::arg("min_t"), py::arg("min_response"), py::arg("threads"),
        py::arg("progress"));
}

}  // namespace mscale::python
