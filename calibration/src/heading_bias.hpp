// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The odometry's heading-rate bias from walls taken to be straight (RefinerOptions::
// straight_walls, docs/reconstruction.md). A bias bends every leg of a drive into a gentle
// arc that neighbouring profiles agree with, so local registration cannot see it; the
// assumption that each straight stretch of the drive runs between straight walls can.
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "omniprof/calibration/trajectory_refiner.hpp"

namespace omniprof::calib {

struct HeadingBiasSettings {
  double min_leg = 2.0;        ///< metres of straight drive for its walls to count
  double leg_band_deg = 15.0;  ///< a leg's odometry heading stays this close to its first
  double max_bias_deg = 2.0;   ///< the bias is sought within +- this per metre
  double keep = 0.7;           ///< fraction of a wall's points its line is fitted to
};

/// Removes `rad_per_m` of yaw per metre travelled from each odometry increment (about the
/// base's z, as a wheel odometry's bias enters) and integrates again from the first pose.
std::vector<Eigen::Isometry3d> remove_heading_bias(const std::vector<ScanProfile>& profiles,
                                                   double rad_per_m);

/// Estimates the bias; `applied` is false when the drive has no leg of `min_leg` metres with
/// a wall, the bias is within three sigmas of none, or it lies at the edge of the search.
HeadingBiasReport estimate_heading_bias(const std::vector<ScanProfile>& profiles,
                                        const Eigen::Isometry3d& base_sensor,
                                        const HeadingBiasSettings& settings = {});

}  // namespace omniprof::calib
