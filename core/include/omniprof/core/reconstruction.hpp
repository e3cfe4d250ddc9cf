// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Profile -> points: eq. 6 on each peak's radius along its ray, then
// T_world_sensor = T_world_base(t) * T_base_sensor (docs/model.md).
#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "omniprof/core/cloud_point.hpp"
#include "omniprof/core/profile.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {

struct ReconstructionOptions {
  /// Accuracy filter: points whose predicted range_sigma exceeds this (metres) are dropped.
  double max_range_sigma = std::numeric_limits<double>::infinity();
};

/// What happened to one profile's peaks.
struct ReconstructionCounts {
  std::size_t points = 0;    ///< appended
  std::size_t filtered = 0;  ///< dropped by max_range_sigma
  std::size_t invalid = 0;   ///< radius outside the model's domain (2ar >= 1) or a bad ray
};

class Reconstructor {
 public:
  /// Throws ConfigError for an invalid sensor file or a negative/NaN max_range_sigma.
  explicit Reconstructor(const SensorConfig& sensor, ReconstructionOptions options = {});

  const SensorModel& model() const { return model_; }

  /// Sensor-frame points (rho cos phi_i, rho sin phi_i, -b) appended to `out`.
  ReconstructionCounts to_sensor(const Profile& profile, std::vector<CloudPoint>& out) const;
  /// World points through `world_base` (T_world_base at the frame's time) and the mount.
  ReconstructionCounts to_world(const Profile& profile, const Eigen::Isometry3d& world_base,
                                std::vector<CloudPoint>& out) const;

 private:
  ReconstructionCounts transform(const Profile& profile, const Eigen::Isometry3d& world_sensor,
                                 std::vector<CloudPoint>& out) const;

  SensorModel model_;
  ReconstructionOptions options_;
  std::vector<double> cos_, sin_;  // per ray
};

}  // namespace omniprof
