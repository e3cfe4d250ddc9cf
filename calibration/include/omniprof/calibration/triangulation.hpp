#pragma once
// Eq. 6 triangulation templated on the scalar type, so that Ceres can
// differentiate it with respect to the parameters being calibrated. For double it
// equals SensorModel::pixel_to_point (tests hold it to that).
#include <Eigen/Core>

namespace omniprof {

template <typename T>
struct TriangulationParams {
  T focal_length;                  ///< F, metres (curvature a = 1 / 4F)
  T baseline;                      ///< b, metres
  Eigen::Matrix<T, 2, 1> center;   ///< mirror centre (cx, cy), pixels
  T pixel;                         ///< effective pixel p / M, metres on the mirror
};

/// The sensor-frame point (rho cos phi, rho sin phi, -b) seen at pixel `uv`. Returns
/// false outside the model's domain (2 a r >= 1), leaving `point` untouched.
template <typename T>
bool triangulate(const TriangulationParams<T>& m, const Eigen::Vector2d& uv, Eigen::Matrix<T, 3, 1>& point) {
  const T a = T(0.25) / m.focal_length;
  const T x = (T(uv.x()) - m.center.x()) * m.pixel;
  const T y = (T(uv.y()) - m.center.y()) * m.pixel;
  const T q = T(4) * a * a * (x * x + y * y);
  if (!(q < T(1))) return false;
  // rho / r, so (x, y) * s is (rho cos phi, rho sin phi) without an atan2 singular at r = 0.
  const T s = (T(1) + T(4) * a * m.baseline) / (T(1) - q);
  point << x * s, y * s, -m.baseline;
  return true;
}

}  // namespace omniprof
