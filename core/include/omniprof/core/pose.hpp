// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Timestamped poses and their interpolation (docs/formats.md: linear in
// position, slerp in rotation, never extrapolated).
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <span>

namespace omniprof {

/// One odometry sample: T_world_base at `timestamp_ns`.
struct PoseSample {
  std::int64_t timestamp_ns = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< unit, [w, x, y, z]

  Eigen::Isometry3d transform() const;
};

/// Interpolates between two samples at `t_ns` (a.timestamp_ns <= t_ns <= b.timestamp_ns).
Eigen::Isometry3d interpolate(const PoseSample& a, const PoseSample& b, std::int64_t t_ns);

/// The pose at `t_ns` from samples sorted by strictly increasing time; nullopt
/// outside [front, back] (never extrapolates) or for an empty span.
std::optional<Eigen::Isometry3d> pose_at(std::span<const PoseSample> samples, std::int64_t t_ns);

}  // namespace omniprof
