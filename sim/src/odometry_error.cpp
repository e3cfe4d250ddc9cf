// SPDX-License-Identifier: BSD-3-Clause
#include "odometry_error.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace omniprof::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Isometry3d increment_with_errors(const Eigen::Isometry3d& step, const OdometryErrorSettings& e,
                                        std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  const double d = step.translation().norm();
  Eigen::Isometry3d out = step;
  out.translation() *= 1.0 + e.scale;
  // A slip: the wheels turn without the robot moving, so the odometry reports extra distance.
  if (d > 0 && uniform(rng) < e.slip_rate * d) out.translation() += e.slip_length * step.translation() / d;
  const double yaw =
      e.heading_bias_deg_per_m * kDeg * d + e.heading_walk_deg * kDeg * std::sqrt(d) * normal(rng);
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * step.linear();
  return out;
}

Eigen::Isometry3d jitter(const OdometryErrorSettings& e, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  const double s = e.jitter_rotation_deg * kDeg;
  const Eigen::Vector3d angles(s * normal(rng), s * normal(rng), s * normal(rng));
  Eigen::Isometry3d j = Eigen::Isometry3d::Identity();
  if (angles.norm() > 0)
    j.linear() = Eigen::AngleAxisd(angles.norm(), angles.normalized()).toRotationMatrix();
  const double p = e.jitter_position;
  j.translation() = Eigen::Vector3d(p * normal(rng), p * normal(rng), p * normal(rng));
  return j;
}

}  // namespace

PoseSample pose_sample(std::int64_t timestamp_ns, const Eigen::Isometry3d& pose) {
  PoseSample s;
  s.timestamp_ns = timestamp_ns;
  s.position = pose.translation();
  s.rotation = Eigen::Quaterniond(pose.linear()).normalized();
  return s;
}

std::vector<PoseSample> corrupt_odometry(const std::vector<PoseSample>& truth,
                                         const OdometryErrorSettings& e) {
  if (!e.active() || truth.empty()) return truth;
  std::mt19937_64 rng(e.seed * 0x9E3779B97F4A7C15ULL + 0x0D0);
  std::vector<PoseSample> out;
  out.reserve(truth.size());
  Eigen::Isometry3d reckoned = truth.front().transform();
  out.push_back(truth.front());
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const Eigen::Isometry3d step = truth[i - 1].transform().inverse() * truth[i].transform();
    reckoned = reckoned * increment_with_errors(step, e, rng);
    out.push_back(pose_sample(truth[i].timestamp_ns, reckoned * jitter(e, rng)));
  }
  return out;
}

}  // namespace omniprof::sim
