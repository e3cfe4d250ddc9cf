// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The least-squares problem of one trajectory-refinement window (docs/reconstruction.md).
// A knot is a correction xi = (omega, v) on the right of an odometry pose,
// T = T_odometry * (R(omega), v), omega an angle-axis vector in the base frame, linear
// between knots. Every term touches one knot or two neighbours, so the normal equations
// are block tridiagonal (6x6 blocks): a Levenberg-Marquardt step is one block sweep
// along the chain instead of a general sparse factorisation.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace omniprof {
class ThreadPool;
}

namespace omniprof::calib {

using Knot = std::array<double, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/// n . (R(omega) q + v) - offset over the point sigma, under a Cauchy loss; xi is
/// (1 - s) knot + s (knot + 1). n = R_odometry^T n_world, offset = n_world . (c - t_odometry).
struct PointTerm {
  std::size_t knot = 0;
  double s = 0;
  Eigen::Vector3d q;  ///< the point in the base frame
  Eigen::Vector3d normal;
  double offset = 0;
};

/// The odometry increment Z from `knot` to the next as a prior, to first order in the
/// corrections: (omega_b - R_Z^T omega_a, v_b - R_Z^T (v_a + omega_a x t_Z)), each part
/// over its sigma.
struct IncrementTerm {
  std::size_t knot = 0;
  Eigen::Matrix3d rz_t;  ///< R_Z^T
  Eigen::Vector3d tz;
  double sigma_rotation = 1;
  double sigma_position = 1;
};

/// Holds a knot's correction at zero along a direction (already weighted).
struct LockTerm {
  std::size_t knot = 0;
  Vector6 direction;
};

struct ChainProblem {
  std::vector<PointTerm> points;  ///< grouped by knot and s (a profile's points together)
  std::vector<IncrementTerm> increments;
  std::vector<LockTerm> locks;
  double point_sigma = 1;
  double loss_scale = 1;  ///< Cauchy scale, in point sigmas

  void clear() {
    points.clear();
    increments.clear();
    locks.clear();
  }
};

/// Minimises the problem over knots [first, end), the others held, the points shared out
/// over the pool's threads; returns the iterations it took, at most `max_iterations`.
int solve_chain(const ChainProblem& problem, std::vector<Knot>& knots, std::size_t first, std::size_t end,
                int max_iterations, ThreadPool& pool);

}  // namespace omniprof::calib
