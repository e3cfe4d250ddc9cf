// SPDX-License-Identifier: BSD-3-Clause
#include "profile_arrays.hpp"

#include <fmt/format.h>

#include "omniprof/core/errors.hpp"

namespace omniprof::python {

Eigen::Isometry3d isometry(const Eigen::Matrix4d& m) {
  Eigen::Isometry3d t;
  t.matrix() = m;
  return t;
}

std::vector<ScanProfile> scan_profiles(const std::vector<Eigen::Matrix4d>& world_base,
                                       const std::vector<FloatArray>& points,
                                       const std::vector<std::int64_t>& timestamps_ns) {
  if (points.size() != world_base.size() || timestamps_ns.size() != world_base.size()) {
    throw ConfigError("points", fmt::format("{} poses, {} point arrays and {} timestamps: give one of each a "
                                            "profile",
                                            world_base.size(), points.size(), timestamps_ns.size()));
  }
  std::vector<ScanProfile> profiles(world_base.size());
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const FloatArray& a = points[k];
    if (a.ndim() != 2 || a.shape(1) != 3) {
      throw ConfigError(fmt::format("points[{}]", k), "expected an (N, 3) array of sensor-frame points");
    }
    profiles[k].timestamp_ns = timestamps_ns[k];
    profiles[k].world_base = isometry(world_base[k]);
    const auto v = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) profiles[k].points.emplace_back(v(i, 0), v(i, 1), v(i, 2));
  }
  return profiles;
}

}  // namespace omniprof::python
