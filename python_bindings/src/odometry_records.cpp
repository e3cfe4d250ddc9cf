// SPDX-License-Identifier: BSD-3-Clause
#include "odometry_records.hpp"

#include <cmath>
#include <string>

#include "numpy_util.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof::python {

std::vector<PoseSample> samples_from(const py::object& rows) {
  const DoubleArray a = require_rows(rows, 8, "odometry");
  std::vector<PoseSample> out(static_cast<std::size_t>(a.shape(0)));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    // NaN or a zero quaternion would interpolate to NaN poses; a timestamp beyond int64 is
    // undefined to convert.
    const Eigen::Vector4d q(r(i, 4), r(i, 5), r(i, 6), r(i, 7));
    bool finite = true;
    for (py::ssize_t j = 0; j < 8; ++j) finite = finite && std::isfinite(r(i, j));
    if (!finite || std::abs(r(i, 0)) >= 9.2e18 || q.norm() < 1e-9) {
      throw ConfigError("odometry", "row " + std::to_string(i) +
                                        (finite ? " has a timestamp beyond int64 or a zero quaternion"
                                                : " holds a NaN or infinite value"));
    }
    auto& s = out[static_cast<std::size_t>(i)];
    s.timestamp_ns = static_cast<std::int64_t>(r(i, 0));
    s.position = {r(i, 1), r(i, 2), r(i, 3)};
    s.rotation = Eigen::Quaterniond(r(i, 4), r(i, 5), r(i, 6), r(i, 7));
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
    out[static_cast<std::size_t>(i)] = {
        r.timestamp_ns, {r.x, r.y, r.z}, Eigen::Quaterniond(r.qw, r.qx, r.qy, r.qz)};
  }
  return out;
}

}  // namespace omniprof::python
