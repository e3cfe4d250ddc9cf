// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// F and b (optionally the mirror centre) by robust non-linear least squares over
// segments of known length (paper Section 3.2): each residual is the distance
// between a segment's two triangulated ends minus the target's length.
#include <cstdint>
#include <span>
#include <vector>

#include "omniprof/calibration/mirror_center.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

/// One segment of the target seen in one frame: its two ends in the image.
struct SegmentObservation {
  std::uint64_t frame = 0;
  Eigen::Vector2d ends[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  ///< (u, v) pixels
  double sigma[2] = {0.1, 0.1};  ///< 1-sigma position uncertainty of each end, pixels
  double length = 0;             ///< true length, metres
};

struct ParamEstimationSettings {
  bool estimate_center = false;  ///< also refine (cx, cy); needs segments in many directions
  double loss_scale = 3.0;       ///< Huber loss knee, in predicted standard deviations
  double outlier_sigma = 5.0;  ///< after the robust fit, residuals beyond this many robust sigmas are dropped
  std::size_t min_segments = 20;     ///< fewer usable segments is an error
  double min_range_ratio = 1.5;      ///< farthest / nearest segment range; less cannot separate F from b
  double max_relative_sigma = 0.01;  ///< sigma(F)/F or sigma(b)/b above this is an error
  int max_iterations = 200;
};

struct RangeError {
  double range = 0;  ///< true range, metres
  double error = 0;  ///< what the other parameters would measure minus the truth, metres
};

struct ParamEstimate {
  SensorConfig sensor;                                ///< the starting sensor with the estimates written in
  double focal_length = 0, baseline = 0;              ///< metres
  double focal_length_sigma = 0, baseline_sigma = 0;  ///< metres, from the covariance
  double correlation = 0;                             ///< between F and b
  Eigen::Vector2d center{0, 0}, center_sigma{0, 0};   ///< pixels (sigma 0 when not estimated)
  double residual = 0;  ///< RMS of (measured - true length) over the segments used, metres
  double cost = 0;      ///< Ceres' final cost (robustified, normalised residuals)
  int iterations = 0;
  std::size_t segments_used = 0;
  std::size_t frames_used = 0;
  double range_min = 0, range_max = 0;   ///< of the segments used, metres
  std::vector<FrameRejection> rejected;  ///< segments dropped, with the reason
  std::vector<RangeError> old_errors;    ///< at 1, 2 and 3 m: starting parameters against the estimate
};

/// Throws CalibrationError with what to capture instead when the segments cannot
/// determine the parameters (too few, all at one distance, no convergence, poorly
/// conditioned, mostly inconsistent with the length).
ParamEstimate estimate_parameters(const SensorConfig& initial, std::span<const SegmentObservation> segments,
                                  const ParamEstimationSettings& settings = {});

/// Predicted 1-sigma of the segment's measured length (metres) from its ends' pixel
/// uncertainties, through the model of `sensor`. 0 when an end cannot be triangulated.
double predicted_length_sigma(const SensorConfig& sensor, const SegmentObservation& segment);

/// Range error `other` makes at true range `rho` when `truth` is right: the radius
/// truth images rho at, triangulated by other, minus rho. Throws DomainError when
/// `other` cannot triangulate that radius.
double range_error(const SensorConfig& truth, const SensorConfig& other, double rho);

}  // namespace omniprof
