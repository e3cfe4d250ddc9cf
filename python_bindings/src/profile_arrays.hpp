// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Profiles from Python arrays, shared by TrajectoryRefiner and MountCalibrator.
#include <pybind11/numpy.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "omniprof/calibration/trajectory_refiner.hpp"

namespace omniprof::python {

namespace py = pybind11;
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

Eigen::Isometry3d isometry(const Eigen::Matrix4d& m);

/// One profile a pose and an (N, 3) array of sensor-frame points; ConfigError ("points",
/// "points[k]") names a mismatch or a wrong shape.
std::vector<ScanProfile> scan_profiles(const std::vector<Eigen::Matrix4d>& world_base,
                                       const std::vector<FloatArray>& points,
                                       const std::vector<std::int64_t>& timestamps_ns);

}  // namespace omniprof::python
