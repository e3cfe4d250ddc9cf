#pragma once
// Ellipses in image coordinates: the mirror rim (calibration) and the paper's
// segment-end method both fit one to boundary points.
#include <Eigen/Core>
#include <span>

namespace omniprof {

struct Ellipse {
  Eigen::Vector2d center{0, 0};  ///< (u, v), pixels
  double major = 0;              ///< full length of the major axis, pixels
  double minor = 0;              ///< full length of the minor axis, pixels
  double angle_deg = 0;          ///< direction of the major axis, from +u towards +v, in [0, 180)

  /// sqrt(1 - (minor / major)^2): 0 for a circle. For a circle seen through a
  /// telecentric lens it is the sine of the tilt between the circle and the image plane.
  double eccentricity() const;
  /// The point at parameter t (radians) on the ellipse.
  Eigen::Vector2d point_at(double t) const;
  /// The two ends of the major axis.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> major_axis_ends() const;
  /// First-order (Sampson) distance of `p` from the curve, pixels, signed: negative inside.
  double distance(const Eigen::Vector2d& p) const;
  /// Unit outward normal of the level set through `p`.
  Eigen::Vector2d normal(const Eigen::Vector2d& p) const;
};

struct EllipseFit {
  Ellipse ellipse;
  double rms_residual = 0;  ///< RMS distance of the points from the fitted curve, pixels
};

/// Direct least-squares fit (Fitzgibbon et al., always an ellipse). Throws
/// CalibrationError with fewer than 6 points or a degenerate point set.
EllipseFit fit_ellipse(std::span<const Eigen::Vector2d> points);

}  // namespace omniprof
