#pragma once
// Small numpy helpers shared by the binding files.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <limits>

#include "omniprof/errors.hpp"

namespace omniprof::python {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Applies `f` to a scalar (raising on a domain error) or element-wise to an array of any
/// shape (out-of-domain elements become NaN), with the GIL released over the loop.
template <typename F>
py::object map_values(const py::object& x, F f) {
  if (!py::isinstance<py::array>(x) && !py::isinstance<py::list>(x) && !py::isinstance<py::tuple>(x)) {
    return py::float_(f(x.cast<double>()));
  }
  const DoubleArray in = DoubleArray::ensure(x);
  if (!in) throw py::type_error("expected a number or an array of numbers");
  DoubleArray out(std::vector<py::ssize_t>(in.shape(), in.shape() + in.ndim()));
  const double* src = in.data();
  double* dst = out.mutable_data();
  const auto n = in.size();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      try {
        dst[i] = f(src[i]);
      } catch (const DomainError&) {
        dst[i] = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  return std::move(out);
}

/// Checks an (N, k) float array and returns it C-contiguous.
inline DoubleArray require_rows(const py::object& x, py::ssize_t k, const char* name) {
  DoubleArray a = DoubleArray::ensure(x);
  if (!a) throw py::type_error(std::string(name) + ": expected an array of numbers");
  if (a.ndim() != 2 || a.shape(1) != k) {
    throw py::value_error(std::string(name) + ": expected shape (N, " + std::to_string(k) + ")");
  }
  return a;
}

}  // namespace omniprof::python
