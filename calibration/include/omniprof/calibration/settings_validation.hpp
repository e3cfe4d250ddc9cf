// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The checks of the calibration settings, run where they are taken (fit_mirror,
// TargetEdgeFinder, estimate_parameters, measure_board): a NaN, a negative threshold or an inverted
// region of interest is a ConfigError naming the setting, never a fit that fails for
// another reason or a silently whole image.
#include "omniprof/calibration/board_measurement.hpp"
#include "omniprof/calibration/mirror_center.hpp"
#include "omniprof/calibration/param_estimation.hpp"
#include "omniprof/calibration/target_edges.hpp"

namespace omniprof {

/// ConfigError with the setting's name as key ("threshold", "max_rms_residual", ...).
void validate(const MirrorFitSettings& settings);
void validate(const EdgeSettings& settings);
void validate(const ParamEstimationSettings& settings);
void validate(const BoardMeasurementSettings& settings);

}  // namespace omniprof
