// SPDX-License-Identifier: BSD-3-Clause
#include "surface_grid.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace omniprof::calib {

std::uint64_t SurfaceGrid::key(const Eigen::Vector3d& p, int dx, int dy, int dz) const {
  // 21 bits a coordinate: +-10 km at 1 cm cells.
  const auto coord = [&](double v, int d) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell_)) + d + (1 << 20)) &
           0x1FFFFF;
  };
  return coord(p.x(), dx) << 42 | coord(p.y(), dy) << 21 | coord(p.z(), dz);
}

void SurfaceGrid::add(const Eigen::Vector3d& point, std::uint32_t frame) {
  cells_[key(point)].push_back({point.cast<float>(), frame});
}

std::optional<PlanePatch> SurfaceGrid::patch(const Eigen::Vector3d& point, std::uint32_t frame,
                                             const PatchQuery& q) const {
  const int reach = static_cast<int>(std::ceil(q.radius / cell_));
  const double r2 = q.radius * q.radius;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  int n = 0;
  for (int dx = -reach; dx <= reach; ++dx) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dz = -reach; dz <= reach; ++dz) {
        const auto it = cells_.find(key(point, dx, dy, dz));
        if (it == cells_.end()) continue;
        for (const Entry& e : it->second) {
          const std::uint32_t apart = e.frame > frame ? e.frame - frame : frame - e.frame;
          if (apart < q.gap) continue;
          const Eigen::Vector3d d =
              e.point.cast<double>() - point;  // relative: keeps the sums well conditioned
          if (d.squaredNorm() > r2) continue;
          sum += d;
          outer += d * d.transpose();
          ++n;
        }
      }
    }
  }
  if (n < q.min_points) return std::nullopt;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  // Two spread directions (not one profile's line) and a thin third.
  if (!(l(1) > r2 / 100) || l(0) > q.planarity * l(1)) return std::nullopt;
  return PlanePatch{point + mean, eig.eigenvectors().col(0)};
}

}  // namespace omniprof::calib
