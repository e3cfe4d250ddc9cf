// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// World points of many profiles sorted into cells, and the local plane they form
// around query points (the surfaces of trajectory refinement).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace omniprof {
class ThreadPool;
}

namespace omniprof::calib {

struct PlanePatch {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

struct PatchQuery {
  double planarity = 0.25;  ///< smallest / middle eigenvalue at most this
  int min_points = 8;
  std::uint32_t gap = 1;  ///< use only profiles at least this many indices from the query's
  std::uint32_t reach =
      1U << 24;  ///< ... and at most this many (a frame index is exact in a float up to 2^24)
};

/// A point whose patch is wanted, and the profile it belongs to.
struct PatchPoint {
  Eigen::Vector3d point;
  std::uint32_t frame = 0;
};

/// One of the points a patch was fitted to (SurfaceGrid::members).
struct PatchMember {
  Eigen::Vector3d point;
  std::uint32_t frame = 0;
};

class SurfaceGrid {
 public:
  /// Patches of `radius` metres; the cells are half of it, so a patch reads the 5x5x5
  /// cells around its point's cell.
  explicit SurfaceGrid(double radius) : radius_(radius), cell_(radius / 2) {}

  void clear();
  void add(const Eigen::Vector3d& point, std::uint32_t frame);
  /// Sorts the points added since clear() into their cells; before patches().
  void build();
  /// For each query: the plane through the points within the radius of profiles far
  /// enough from its own; nullopt where they are too few, all on a line, or not flat.
  /// Queries in the same cell share the cell look-ups; `pool` runs cells in parallel.
  void patches(const std::vector<PatchPoint>& queries, const PatchQuery& query, ThreadPool& pool,
               std::vector<std::optional<PlanePatch>>& out);
  /// The points the patch of `p` is fitted to (within the radius, of profiles far enough),
  /// for callers whose residuals move with them (mount calibration). Not vectorised.
  void members(const PatchPoint& p, const PatchQuery& query, std::vector<PatchMember>& out) const;

 private:
  struct Entry {
    Eigen::Vector3d point;
    std::uint32_t frame;
    std::uint64_t key;
  };
  struct Span {
    std::uint32_t begin = 0, end = 0;
    Eigen::Vector3d low;  // the cell's corner
  };
  static constexpr int kReach = 2;
  static constexpr int kSpans = (2 * kReach + 1) * (2 * kReach + 1) * (2 * kReach + 1);

  std::uint64_t key(const Eigen::Vector3d& p) const;
  Eigen::Vector3i cell(const Eigen::Vector3d& p) const;
  bool beyond(const Span& span, const Eigen::Vector3d& p) const;
  void patches_of_cell(std::size_t group, const std::vector<PatchPoint>& queries, const PatchQuery& q,
                       std::vector<std::optional<PlanePatch>>& out) const;
  struct Moments;
  void pad();
  /// The points of `cells` within the radius of p, of profiles far enough, into m.
  void add_cells(std::span<const Span> cells, const PatchPoint& p, const PatchQuery& q, Moments& m) const;
  /// The occupied cells among the 5x5x5 around c, into out (room for kSpans); their count.
  int occupied_around(const Eigen::Vector3i& c, Span* out) const;
  /// The patch of p from the points of the occupied cells around its own.
  std::optional<PlanePatch> patch(const PatchPoint& p, std::span<const Span> cells,
                                  const PatchQuery& q) const;

  double radius_;
  double cell_;
  std::vector<Entry> entries_;  // sorted by key after build()
  // The points of each cell, relative to its corner, padded to a multiple of eight (a
  // frame index is exact in a float up to 2^24).
  std::vector<float> xs_, ys_, zs_, frames_;
  std::vector<std::uint64_t> keys_;    // the occupied cells, ascending
  std::vector<std::uint32_t> starts_;  // their first points in xs_..., and the end
  std::vector<std::uint64_t> query_keys_;
  std::vector<std::uint32_t> order_;   // queries sorted by cell
  std::vector<std::uint32_t> groups_;  // where each cell's queries start in order_, and order_.size()
};

}  // namespace omniprof::calib
