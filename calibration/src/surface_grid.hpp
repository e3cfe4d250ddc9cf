// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// World points of many profiles in a hash grid, and the local plane they form
// around a query point (the surfaces of trajectory refinement).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace omniprof::calib {

struct PlanePatch {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

struct PatchQuery {
  double radius = 0.03;     ///< metres
  double planarity = 0.25;  ///< smallest / middle eigenvalue at most this
  int min_points = 8;
  std::uint32_t gap = 1;  ///< use only profiles at least this many indices from the query's
};

class SurfaceGrid {
 public:
  explicit SurfaceGrid(double cell) : cell_(cell) {}

  void clear() { cells_.clear(); }
  void add(const Eigen::Vector3d& point, std::uint32_t frame);
  /// The plane through the points near `point` of profiles far enough from `frame`;
  /// nullopt where they are too few, all on a line, or not flat.
  std::optional<PlanePatch> patch(const Eigen::Vector3d& point, std::uint32_t frame,
                                  const PatchQuery& query) const;

 private:
  struct Entry {
    Eigen::Vector3f point;
    std::uint32_t frame;
  };
  std::uint64_t key(const Eigen::Vector3d& p, int dx = 0, int dy = 0, int dz = 0) const;

  double cell_;
  std::unordered_map<std::uint64_t, std::vector<Entry>> cells_;
};

}  // namespace omniprof::calib
