// The parts of the extension module, one per area of the library.
#pragma once
#include <pybind11/pybind11.h>

namespace mscale::python {

void bindScans(pybind11::module_& m);     // read, normals
void bindAnalysis(pybind11::module_& m);  // analyze, Analysis, load, pertinent_scales, Equalizer, analyze_file
void bindMeshes(pybind11::module_& m);    // curvature, igss, simplify
void bindSalient(pybind11::module_& m);   // salient, export

}  // namespace mscale::python
