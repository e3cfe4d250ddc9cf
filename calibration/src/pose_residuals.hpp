// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Ceres residuals of trajectory refinement. A knot is a correction xi = (omega, v)
// on the right of an odometry pose: T = T_odometry * (R(omega), v), omega an angle-axis
// vector in the base frame; between knots xi is interpolated linearly.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>

namespace omniprof::calib {

/// n . (T_odometry (R(omega) q + v)) - n . c, divided by sigma, written in the base frame
/// as n_base . (R(omega) q + v) - offset with n_base = R_odometry^T n and
/// offset = n . (c - t_odometry).
struct PointToPlane {
  Eigen::Vector3d q;       ///< the point in the base frame
  Eigen::Vector3d normal;  ///< n_base
  double offset = 0;
  double s = 0;  ///< interpolation weight of the second knot
  double sigma = 1;

  template <typename T>
  T residual(const T* w, const T* v) const {
    const T point[3] = {T(q.x()), T(q.y()), T(q.z())};
    T rotated[3];
    ceres::AngleAxisRotatePoint(w, point, rotated);
    T r = T(-offset);
    for (int i = 0; i < 3; ++i) r += T(normal(i)) * (rotated[i] + v[i]);
    return r / T(sigma);
  }
  // One knot (a profile on it).
  template <typename T>
  bool operator()(const T* a, T* r) const {
    r[0] = residual(a, a + 3);
    return true;
  }
  // Between two knots.
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    T x[6];
    for (int i = 0; i < 6; ++i) x[i] = (1.0 - s) * a[i] + s * b[i];
    r[0] = residual(x, x + 3);
    return true;
  }
};

/// The odometry increment Z from knot j to j + 1 as a prior, to first order in the
/// corrections: Z^-1 (E_j^-1 Z E_j+1) ~ (omega_j+1 - R_Z^T omega_j,
/// v_j+1 - R_Z^T (v_j + omega_j x t_Z)), each part over its sigma.
struct IncrementPrior {
  Eigen::Matrix3d rz_t;  ///< R_Z^T
  Eigen::Vector3d tz;
  double sigma_rotation = 1;
  double sigma_position = 1;

  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> wa(a), va(a + 3), wb(b), vb(b + 3);
    const Eigen::Matrix<T, 3, 1> rot = wb - rz_t.cast<T>() * wa;
    const Eigen::Matrix<T, 3, 1> pos = vb - rz_t.cast<T>() * (va + wa.cross(tz.cast<T>()));
    for (int i = 0; i < 3; ++i) {
      r[i] = rot(i) / T(sigma_rotation);
      r[i + 3] = pos(i) / T(sigma_position);
    }
    return true;
  }
};

/// Holds a knot's correction at zero along one direction (a degenerate eigenvector
/// of the window, in units of rad * lever and metres).
struct DirectionLock {
  Eigen::Matrix<double, 6, 1> direction;  ///< already scaled by the lever and the weight
  template <typename T>
  bool operator()(const T* a, T* r) const {
    r[0] = T(0);
    for (int i = 0; i < 6; ++i) r[0] += T(direction(i)) * a[i];
    return true;
  }
};

}  // namespace omniprof::calib
