// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Profiles of a simulated drive straight from the virtual sensor's ray truth (no
// rendering), posed by its odometry: fast input for the refinement tests.
#include <cstdint>
#include <vector>

#include "omniprof/calibration/trajectory_refiner.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

namespace omniprof::test {

/// Every `ray_stride`-th ray's true point of each frame, in the sensor frame, with
/// Gaussian range noise of `range_noise` metres (from `seed`), and the odometry pose at
/// the frame's time.
std::vector<ScanProfile> drive_profiles(const VirtualSensor& sensor, int ray_stride, double range_noise,
                                        std::uint64_t seed = 7);

/// RMS distance of the profiles' points, posed by `world_base` and `base_sensor`, to the true scene.
double rms_to_truth(const VirtualSensor& sensor, const std::vector<ScanProfile>& profiles,
                    const std::vector<Eigen::Isometry3d>& world_base, const Eigen::Isometry3d& base_sensor);

/// RMS distance between the points posed by two trajectories.
double rms_between(const std::vector<ScanProfile>& profiles, const std::vector<Eigen::Isometry3d>& a,
                   const std::vector<Eigen::Isometry3d>& b, const Eigen::Isometry3d& base_sensor);

/// The corridor's local wall thickness: the points of its walls, floor and ceiling
/// (told apart by where the true trajectory puts them) posed by `world_base`, cut into
/// square patches of `patch` metres along each surface; the RMS of their distances to each
/// patch's best-fit plane, over all patches of at least 100 points.
double corridor_wall_thickness(const VirtualSensor& sensor, const std::vector<ScanProfile>& profiles,
                               const std::vector<Eigen::Isometry3d>& world_base, double patch);

}  // namespace omniprof::test
