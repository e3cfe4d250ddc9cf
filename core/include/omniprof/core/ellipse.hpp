// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// An ellipse in image coordinates, by its full axes: the mirror rim the virtual sensor draws
// and calibration fits, and the paper's segment-end method.
#include <Eigen/Core>
#include <utility>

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

}  // namespace omniprof
