// SPDX-License-Identifier: BSD-3-Clause
#include "drive_profiles.hpp"

#include <cmath>
#include <random>

#include "omniprof/core/sensor_model.hpp"

namespace omniprof::test {

std::vector<ScanProfile> drive_profiles(const VirtualSensor& sensor, int ray_stride, double range_noise) {
  const SensorModel model(sensor.true_sensor());
  const auto odometry = sensor.odometry();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, range_noise);
  std::vector<ScanProfile> out;
  for (std::size_t k = 0; k < sensor.frame_count(); ++k) {
    ScanProfile p;
    p.timestamp_ns = sensor.frame_info(k).device_timestamp_ns;
    p.world_base = pose_at(odometry, p.timestamp_ns).value();
    const auto rays = sensor.ray_truth(k);
    for (std::size_t i = 0; i < rays.size(); i += static_cast<std::size_t>(ray_stride)) {
      if (!rays[i].hit) continue;
      const double phi = model.ray_angle(static_cast<int>(i));
      const double rho = rays[i].range + (range_noise > 0 ? noise(rng) : 0.0);
      p.points.emplace_back(static_cast<float>(rho * std::cos(phi)), static_cast<float>(rho * std::sin(phi)),
                            static_cast<float>(-model.baseline()));
    }
    out.push_back(std::move(p));
  }
  return out;
}

double rms_to_truth(const VirtualSensor& sensor, const std::vector<ScanProfile>& profiles,
                    const std::vector<Eigen::Isometry3d>& world_base, const Eigen::Isometry3d& base_sensor) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const Eigen::Isometry3d pose = world_base[k] * base_sensor;
    for (const auto& p : profiles[k].points) {
      sum += std::pow(sensor.scene(k).distance(pose * p.cast<double>()), 2);
      ++n;
    }
  }
  return std::sqrt(sum / static_cast<double>(n));
}

double rms_between(const std::vector<ScanProfile>& profiles, const std::vector<Eigen::Isometry3d>& a,
                   const std::vector<Eigen::Isometry3d>& b, const Eigen::Isometry3d& base_sensor) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    for (const auto& p : profiles[k].points) {
      sum +=
          ((a[k] * base_sensor) * p.cast<double>() - (b[k] * base_sensor) * p.cast<double>()).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(sum / static_cast<double>(n));
}

}  // namespace omniprof::test
