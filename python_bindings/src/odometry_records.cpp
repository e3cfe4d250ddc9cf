// SPDX-License-Identifier: BSD-3-Clause
#include "odometry_records.hpp"

#include <cmath>
#include <string>

#include "numpy_util.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof::python {

namespace {

// A NaN or a zero quaternion would interpolate to NaN poses; q is (w, x, y, z).
PoseSample checked_sample(py::ssize_t row, std::int64_t timestamp_ns, const Eigen::Vector3d& position,
                          const Eigen::Vector4d& q) {
  if (!position.allFinite() || !q.allFinite())
    throw ConfigError("odometry", "row " + std::to_string(row) + " holds a NaN or infinite value");
  if (q.norm() < 1e-9) throw ConfigError("odometry", "row " + std::to_string(row) + " has a zero quaternion");
  return {timestamp_ns, position, Eigen::Quaterniond(q(0), q(1), q(2), q(3))};
}

}  // namespace

std::vector<PoseSample> samples_from(const py::object& rows) {
  const DoubleArray a = require_rows(rows, 8, "odometry");
  std::vector<PoseSample> out(static_cast<std::size_t>(a.shape(0)));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    // A timestamp that is no number or beyond int64 is undefined to convert.
    if (!std::isfinite(r(i, 0)) || std::abs(r(i, 0)) >= 9.2e18) {
      throw ConfigError("odometry", "row " + std::to_string(i) +
                                        (std::isfinite(r(i, 0)) ? " has a timestamp beyond int64"
                                                                : " holds a NaN or infinite value"));
    }
    out[static_cast<std::size_t>(i)] =
        checked_sample(i, static_cast<std::int64_t>(r(i, 0)), {r(i, 1), r(i, 2), r(i, 3)},
                       {r(i, 4), r(i, 5), r(i, 6), r(i, 7)});
  }
  return out;
}

RecordArray odometry_records(std::span<const PoseSample> samples) {
  RecordArray out(static_cast<py::ssize_t>(samples.size()));
  auto* r = out.mutable_data();
  for (const PoseSample& s : samples) {
    *r++ = {s.timestamp_ns, s.position.x(), s.position.y(), s.position.z(),
            s.rotation.w(), s.rotation.x(), s.rotation.y(), s.rotation.z()};
  }
  return out;
}

std::vector<PoseSample> odometry_from(const py::object& odometry) {
  // Equal, not identical: records that crossed a process boundary carry an unpickled dtype.
  if (!py::isinstance<py::array>(odometry) || !py::reinterpret_borrow<py::array>(odometry)
                                                   .dtype()
                                                   .attr("__eq__")(py::dtype::of<OdometryRecord>())
                                                   .cast<bool>()) {
    return samples_from(odometry);
  }
  const auto a = RecordArray::ensure(odometry);
  std::vector<PoseSample> out(static_cast<std::size_t>(a.size()));
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    const OdometryRecord& r = a.data()[i];
    out[static_cast<std::size_t>(i)] =
        checked_sample(i, r.timestamp_ns, {r.x, r.y, r.z}, {r.qw, r.qx, r.qy, r.qz});
  }
  return out;
}

}  // namespace omniprof::python
