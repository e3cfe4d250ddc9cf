// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/pose.hpp"

#include <algorithm>

namespace omniprof {

Eigen::Isometry3d PoseSample::transform() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation.normalized().toRotationMatrix();
  t.translation() = position;
  return t;
}

Eigen::Isometry3d interpolate(const PoseSample& a, const PoseSample& b, std::int64_t t_ns) {
  const auto span = b.timestamp_ns - a.timestamp_ns;
  const double s = span > 0 ? static_cast<double>(t_ns - a.timestamp_ns) / static_cast<double>(span) : 0.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // slerp takes the shorter arc, so q and -q samples interpolate alike.
  t.linear() = a.rotation.normalized().slerp(s, b.rotation.normalized()).toRotationMatrix();
  t.translation() = (1.0 - s) * a.position + s * b.position;
  return t;
}

std::optional<Eigen::Isometry3d> pose_at(std::span<const PoseSample> samples, std::int64_t t_ns) {
  if (samples.empty() || t_ns < samples.front().timestamp_ns || t_ns > samples.back().timestamp_ns) {
    return std::nullopt;
  }
  const auto after = std::upper_bound(samples.begin(), samples.end(), t_ns,
                                      [](std::int64_t t, const PoseSample& s) { return t < s.timestamp_ns; });
  if (after == samples.end()) return samples.back().transform();
  return interpolate(*(after - 1), *after, t_ns);
}

}  // namespace omniprof
