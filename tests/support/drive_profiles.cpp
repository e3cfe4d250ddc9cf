// SPDX-License-Identifier: BSD-3-Clause
#include "drive_profiles.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "omniprof/core/sensor_model.hpp"

namespace omniprof::test {

std::vector<ScanProfile> drive_profiles(const VirtualSensor& sensor, int ray_stride, double range_noise,
                                        std::uint64_t seed) {
  const SensorModel model(sensor.true_sensor());
  const auto odometry = sensor.odometry();
  std::mt19937_64 rng(seed);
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

double corridor_wall_thickness(const VirtualSensor& sensor, const std::vector<ScanProfile>& profiles,
                               const std::vector<Eigen::Isometry3d>& world_base, double patch) {
  const double w = sensor.config().corridor.width, h = sensor.config().corridor.height;
  const Eigen::Isometry3d& mount = sensor.sensor().mount;
  // (surface, patch along x, patch across) -> the points; surfaces: left, right, floor, ceiling.
  std::map<std::tuple<int, int, int>, std::vector<Eigen::Vector3d>> patches;
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const Eigen::Isometry3d truth = sensor.base_pose(k) * mount, posed = world_base[k] * mount;
    for (const auto& p : profiles[k].points) {
      const Eigen::Vector3d t = truth * p.cast<double>();
      // Within 1 mm (5 sigma of the range noise) of a plane: not on the objects.
      const int surface = std::abs(t.y() - w / 2) < 1e-3   ? 0
                          : std::abs(t.y() + w / 2) < 1e-3 ? 1
                          : std::abs(t.z()) < 1e-3         ? 2
                          : std::abs(t.z() - h) < 1e-3     ? 3
                                                           : -1;
      if (surface < 0) continue;
      const double across = surface < 2 ? t.z() : t.y();
      patches[{surface, static_cast<int>(std::floor(t.x() / patch)),
               static_cast<int>(std::floor(across / patch))}]
          .push_back(posed * p.cast<double>());
    }
  }
  double sum = 0;
  std::size_t n = 0;
  for (const auto& [where, points] : patches) {
    if (points.size() < 100) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
    const Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
    for (const auto& p : points) sum += std::pow(normal.dot(p - mean), 2);
    n += points.size();
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0;
}

}  // namespace omniprof::test
