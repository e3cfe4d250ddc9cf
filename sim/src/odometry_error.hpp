// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The odometry error model of the virtual sensor (docs/simulation.md, "odometry_error").
#include <vector>

#include "omniprof/core/pose.hpp"
#include "omniprof/sim/simulation_config.hpp"

namespace omniprof::sim {

/// The sample of a rigid transform at a time (its rotation normalised).
PoseSample pose_sample(std::int64_t timestamp_ns, const Eigen::Isometry3d& pose);

/// Odometry as a wheeled robot would report it along the true samples `truth`
/// (sorted in time): the true increments dead-reckoned with the scale error, the
/// heading bias and random walk and the slips, then each sample jittered in 6 DoF.
/// The first sample is exact. Deterministic for a given `settings.seed`.
std::vector<PoseSample> corrupt_odometry(const std::vector<PoseSample>& truth,
                                         const OdometryErrorSettings& settings);

}  // namespace omniprof::sim
