// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Fitting an ellipse (omniprof/core/ellipse.hpp) to boundary points: the mirror rim
// (calibration) and the paper's segment-end method.
#include <Eigen/Core>
#include <span>

#include "omniprof/core/ellipse.hpp"

namespace omniprof {

struct EllipseFit {
  Ellipse ellipse;
  double rms_residual = 0;  ///< RMS distance of the points from the fitted curve, pixels
};

/// Direct least-squares fit (Fitzgibbon et al., always an ellipse). Throws
/// CalibrationError with fewer than 6 points or a degenerate point set.
EllipseFit fit_ellipse(std::span<const Eigen::Vector2d> points);

}  // namespace omniprof
