// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Eq. 6 of the model (docs/model.md), written once on the scalar type as Sophus writes its
// maps: SensorModel evaluates it in double, the calibration's Ceres cost in ceres::Jet, so
// the two cannot drift apart.

namespace omniprof {

/// rho / r = (1 + 4ab) / (1 - 4 a^2 r^2) from r^2: the factor that takes the point (x, y) on
/// the mirror to (rho cos phi, rho sin phi) without an atan2, which is singular at r = 0.
/// a = 1 / 4F (1/m), b the baseline (m), r in metres on the mirror. Valid for 4 a^2 r^2 < 1;
/// callers check the domain.
template <typename T>
T range_over_radius(const T& r_squared, const T& a, const T& b) {
  return (T(1) + T(4) * a * b) / (T(1) - T(4) * a * a * r_squared);
}

/// Eq. 6: the range rho = (1 + 4ab) r / (1 - 4 a^2 r^2) seen at radius r (metres) on the mirror.
template <typename T>
T range_from_radius(const T& r, const T& a, const T& b) {
  return r * range_over_radius(r * r, a, b);
}

}  // namespace omniprof
