// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The paper's validation (Section 3.3, Table 6, Figure 12): the side of a square
// board measured from each frame, summarised per direction and against distance.
#include <span>
#include <vector>

#include "omniprof/calibration/param_estimation.hpp"

namespace omniprof {

struct BoardSample {
  std::uint64_t frame = 0;
  double side = 0;           ///< measured, metres
  double sigma = 0;          ///< predicted 1-sigma of `side`, metres
  double distance = 0;       ///< range of the segment's midpoint, metres
  double direction_deg = 0;  ///< phi of the midpoint, degrees
};

struct BoardDirection {
  double direction_deg = 0;  ///< mean of the samples'
  std::size_t count = 0;
  double mean = 0, std = 0;  ///< measured side, metres (sample standard deviation)
  double mean_error = 0;     ///< mean - nominal side, metres
  double distance_min = 0, distance_max = 0;
  std::vector<std::size_t> samples;  ///< indices into BoardMeasurement::samples, by distance
};

struct BoardMeasurement {
  double nominal = 0;  ///< side, metres
  std::vector<BoardSample> samples;
  std::vector<BoardDirection> directions;    ///< by increasing direction
  double mean = 0, std = 0, mean_error = 0;  ///< over every sample
  std::vector<FrameRejection> rejected;      ///< segments the model cannot triangulate
};

struct BoardMeasurementSettings {
  double nominal = 0.310;            ///< the board's side, metres
  double direction_tolerance = 3.0;  ///< degrees: samples this close in direction form one group
};

/// Measures every segment with `sensor` and summarises. Throws CalibrationError
/// when no segment can be measured.
BoardMeasurement measure_board(const SensorConfig& sensor, std::span<const SegmentObservation> segments,
                               const BoardMeasurementSettings& settings = {});

}  // namespace omniprof
