// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Small numpy helpers shared by the binding files.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <limits>
#include <span>

#include "omniprof/core/errors.hpp"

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

#include "omniprof/core/frame.hpp"
#include "omniprof/core/pose.hpp"

namespace omniprof::python {

/// Odometry samples as (N, 8) rows: timestamp_ns, x, y, z (m), qw, qx, qy, qz.
inline DoubleArray odometry_rows(std::span<const PoseSample> samples) {
  DoubleArray out({static_cast<py::ssize_t>(samples.size()), py::ssize_t{8}});
  auto w = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < out.shape(0); ++i) {
    const auto& s = samples[static_cast<std::size_t>(i)];
    const double row[8] = {static_cast<double>(s.timestamp_ns),
                           s.position.x(),
                           s.position.y(),
                           s.position.z(),
                           s.rotation.w(),
                           s.rotation.x(),
                           s.rotation.y(),
                           s.rotation.z()};
    for (py::ssize_t j = 0; j < 8; ++j) w(i, j) = row[j];
  }
  return out;
}

/// A 2-D uint8/uint16 numpy image as a FrameView over the same memory (no copy).
/// Row strides of any size are fine; an image whose pixels are not adjacent within a
/// row (a column-strided view) is copied into `scratch` first, since FrameView has no
/// column stride. Raises TypeError for another dtype, ValueError for another shape.
inline FrameView image_view(const py::array& image, int bit_depth, py::array& scratch) {
  const bool u8 = py::isinstance<py::array_t<std::uint8_t>>(image);
  const bool u16 = py::isinstance<py::array_t<std::uint16_t>>(image);
  if (!u8 && !u16) {
    throw py::type_error("image: expected a uint8 or uint16 array, got dtype " +
                         py::str(image.dtype()).cast<std::string>());
  }
  if (image.ndim() != 2) {
    throw py::value_error("image: expected a 2-D (height, width) array, got " + std::to_string(image.ndim()) +
                          " dimensions");
  }
  if (bit_depth < 0 || bit_depth > 16) {
    throw ConfigError("bit_depth", "must be 0 (from the array's dtype or the sensor) or 1 to 16, got " +
                                       std::to_string(bit_depth));
  }
  py::array source = image;
  if (image.strides(1) != image.itemsize() || image.strides(0) < image.shape(1) * image.itemsize()) {
    scratch = py::array(image.dtype(), {image.shape(0), image.shape(1)});
    scratch[py::slice(0, image.shape(0), 1)] = image;
    source = scratch;
  }
  FrameView v;
  v.data = static_cast<const std::uint8_t*>(source.data());
  v.width = static_cast<int>(source.shape(1));
  v.height = static_cast<int>(source.shape(0));
  v.stride = source.strides(0);
  v.format = u8 ? PixelFormat::Mono8 : PixelFormat::Mono16;
  v.bit_depth = u8 ? 8 : (bit_depth > 8 ? bit_depth : 16);
  validate(v);
  return v;
}

/// A numpy array over `view`'s pixels whose base object `owner` keeps them alive.
inline py::array view_array(const FrameView& view, const py::object& owner) {
  const auto h = static_cast<py::ssize_t>(view.height);
  const auto w = static_cast<py::ssize_t>(view.width);
  const auto item = static_cast<py::ssize_t>(view.bytes_per_pixel());
  const py::dtype dtype =
      view.format == PixelFormat::Mono8 ? py::dtype::of<std::uint8_t>() : py::dtype::of<std::uint16_t>();
  py::array out(dtype, {h, w}, {static_cast<py::ssize_t>(view.stride), item}, view.data, owner);
  // Read-only: the pixels belong to a camera or decode buffer.
  py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return out;
}

}  // namespace omniprof::python
