// numpy arrays in and out of mscale: what is copied, and who owns the result.
//
// In: an (N, 3) array of float32 or float64 in any memory order is converted once into the
// library's interleaved double (positions) or float (normals) vector; that copy is the only
// one, and it is what the engine streams from. Out: a result vector is moved into a capsule
// that the numpy array keeps alive, so no result is ever copied.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace mscale::python {

namespace py = pybind11;

/// `a` as N x 3 values of T (row-major), refusing (ValueError) anything but a 2-D array of
/// 3 columns of real numbers. `what` names the argument in the message.
template <class T>
std::vector<T> rows3(const py::handle& a, const char* what) {
  py::array arr = py::array::ensure(a);
  if (!arr) throw py::value_error(std::string(what) + ": not an array");
  if (arr.ndim() != 2 || arr.shape(1) != 3)
    throw py::value_error(std::string(what) + ": expected shape (N, 3), got " + std::string(py::str(py::getattr(arr, "shape"))));
  const char kind = arr.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error(std::string(what) + ": expected float32 or float64 values, got " + std::string(py::str(py::handle(arr.dtype()))));
  auto c = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(arr);
  return std::vector<T>(c.data(), c.data() + c.size());
}

/// A 1-D array of n values of T, or ValueError.
template <class T>
std::vector<T> column(const py::handle& a, size_t n, const char* what) {
  auto c = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!c || c.ndim() != 1 || size_t(c.shape(0)) != n)
    throw py::value_error(std::string(what) + ": expected a 1-D array of " + std::to_string(n) + " values");
  return std::vector<T>(c.data(), c.data() + c.size());
}

/// A numpy array over `v`, which it now owns (no copy).
template <class T>
py::array_t<T> owned(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, heap->data(), owner);
}

/// A read-only numpy array over `v`, kept alive by `owner` (the Python object that holds v).
template <class T>
py::array_t<T> view(const std::vector<T>& v, std::vector<py::ssize_t> shape, py::handle owner) {
  py::array_t<T> a(shape, v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace mscale::python
