// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Triangulation templated on the scalar type, so that Ceres can differentiate it with
// respect to the parameters being calibrated. It evaluates eq. 6 through the same
// range_over_radius() as SensorModel, so for double it equals SensorModel::pixel_to_point.
#include <Eigen/Core>

#include "omniprof/core/range_equation.hpp"

namespace omniprof {

template <typename T>
struct TriangulationParams {
  T focal_length;                 ///< F, metres (curvature a = 1 / 4F)
  T baseline;                     ///< b, metres
  Eigen::Matrix<T, 2, 1> center;  ///< mirror centre (cx, cy), pixels
  T pixel;                        ///< effective pixel p / M, metres on the mirror
};

/// The sensor-frame point (rho cos phi, rho sin phi, -b) seen at pixel `uv`. Returns
/// false outside the model's domain (2 a r >= 1), leaving `point` untouched.
template <typename T>
bool triangulate(const TriangulationParams<T>& m, const Eigen::Vector2d& uv, Eigen::Matrix<T, 3, 1>& point) {
  const T a = T(0.25) / m.focal_length;
  const T x = (T(uv.x()) - m.center.x()) * m.pixel;
  const T y = (T(uv.y()) - m.center.y()) * m.pixel;
  const T r_squared = x * x + y * y;
  if (!(T(4) * a * a * r_squared < T(1))) return false;
  const T s = range_over_radius(r_squared, a, m.baseline);
  point << x * s, y * s, -m.baseline;
  return true;
}

}  // namespace omniprof
