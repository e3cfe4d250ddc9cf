// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The report of a parameter calibration, built once for `omniprof calibrate params --json`
// and Python's ParamEstimate.to_dict() (fields in docs/cli.md).
#include <cstddef>
#include <string>
#include <vector>

#include "omniprof/calibration/mirror_center.hpp"
#include "omniprof/calibration/param_estimation.hpp"
#include "omniprof/core/ellipse.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

/// estimate_parameters() with what it was run on: the frames looked at and every rejection.
struct CalibrationReport {
  ParamEstimate estimate;
  SensorConfig start;                    ///< the sensor the estimation started from
  std::size_t frames = 0;                ///< frames looked at
  std::vector<FrameRejection> rejected;  ///< finding the segment ends, then the fit
  bool center_estimated = false;         ///< the settings' estimate_center
};

/// Runs estimate_parameters() on `segments`, found in `frames` frames with the rejections
/// `rejected`; throws CalibrationError as it does.
CalibrationReport calibrate_parameters(const SensorConfig& start,
                                       std::span<const SegmentObservation> segments, std::size_t frames,
                                       std::vector<FrameRejection> rejected,
                                       const ParamEstimationSettings& settings);

/// The `omniprof calibrate params --json` object without "output", as JSON text.
std::string calibration_report_json(const CalibrationReport& report);

/// {center, axes: [major, minor] full lengths, angle_deg, eccentricity}, pixels: the
/// ellipse fields of `omniprof calibrate mirror --json`, as JSON text.
std::string ellipse_json(const Ellipse& ellipse);

}  // namespace omniprof
