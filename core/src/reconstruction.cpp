// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/reconstruction.hpp"

#include <cmath>

#include "omniprof/core/errors.hpp"

namespace omniprof {

Reconstructor::Reconstructor(const SensorConfig& sensor, ReconstructionOptions options)
    : model_(sensor), options_(options) {
  if (!(options_.max_range_sigma > 0))
    throw ConfigError("max_range_sigma", "must be a positive number of metres");
  const int n = sensor.extraction.rays;
  cos_.resize(n);
  sin_.resize(n);
  for (int i = 0; i < n; ++i) {
    cos_[i] = std::cos(model_.ray_angle(i));
    sin_[i] = std::sin(model_.ray_angle(i));
  }
}

ReconstructionCounts Reconstructor::to_sensor(const Profile& profile, std::vector<CloudPoint>& out) const {
  return transform(profile, Eigen::Isometry3d::Identity(), out);
}

ReconstructionCounts Reconstructor::to_world(const Profile& profile, const Eigen::Isometry3d& world_base,
                                             std::vector<CloudPoint>& out) const {
  return transform(profile, world_base * model_.config().mount, out);
}

ReconstructionCounts Reconstructor::transform(const Profile& profile, const Eigen::Isometry3d& world_sensor,
                                              std::vector<CloudPoint>& out) const {
  ReconstructionCounts counts;
  const Eigen::Matrix3d r = world_sensor.linear();
  const Eigen::Vector3d t = world_sensor.translation();
  const double a2 = 4.0 * model_.curvature() * model_.curvature();
  const double k = 1.0 + 4.0 * model_.curvature() * model_.baseline();
  const double p = model_.effective_pixel();
  const double b = model_.baseline();
  const int rays = static_cast<int>(cos_.size());
  const auto frame = static_cast<std::uint32_t>(profile.frame.index);
  for (const Peak& peak : profile.peaks) {
    const double radius = peak.radius * p;
    const double q = a2 * radius * radius;
    if (peak.ray < 0 || peak.ray >= rays || !(radius >= 0.0) || !(q < 1.0)) {
      ++counts.invalid;
      continue;
    }
    // Eq. 6 and its derivative inline: this loop runs for every peak of every frame.
    const double rho = k * radius / (1.0 - q);
    const double sigma = k * (1.0 + q) / ((1.0 - q) * (1.0 - q)) * peak.sigma * p;
    if (sigma > options_.max_range_sigma) {
      ++counts.filtered;
      continue;
    }
    const Eigen::Vector3d world = r * Eigen::Vector3d(rho * cos_[peak.ray], rho * sin_[peak.ray], -b) + t;
    out.push_back({static_cast<float>(world.x()), static_cast<float>(world.y()),
                   static_cast<float>(world.z()), peak.intensity, peak.ray, frame, static_cast<float>(sigma),
                   profile.frame.device_timestamp_ns});
    ++counts.points;
  }
  return counts;
}

}  // namespace omniprof
