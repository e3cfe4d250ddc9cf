// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Odometry between NumPy and PoseSample: (N, 8) rows of doubles, or odometry_dtype records
// whose int64 timestamps keep epoch nanoseconds exact (a double holds 53 bits).
#include <pybind11/numpy.h>

#include <cstdint>
#include <span>
#include <vector>

#include "omniprof/core/pose.hpp"

namespace omniprof::python {

namespace py = pybind11;

struct OdometryRecord {
  std::int64_t timestamp_ns;
  double x, y, z, qw, qx, qy, qz;
};
using RecordArray = py::array_t<OdometryRecord, py::array::c_style | py::array::forcecast>;

/// (N, 8) rows timestamp_ns, x, y, z, qw, qx, qy, qz -> samples (odometry_rows() goes back);
/// ConfigError "odometry" names a row with a NaN, a zero quaternion or a time beyond int64.
std::vector<PoseSample> samples_from(const py::object& rows);

/// Samples as odometry_dtype records (registered by bind_dataset).
RecordArray odometry_records(std::span<const PoseSample> samples);

/// odometry_dtype records exactly, or (N, 8) rows as samples_from() reads them.
std::vector<PoseSample> odometry_from(const py::object& odometry);

}  // namespace omniprof::python
