// SPDX-License-Identifier: BSD-3-Clause
#include "surface_grid.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "omniprof/core/thread_pool.hpp"

namespace omniprof::calib {
namespace {

// 21 bits a coordinate: +-10 km at 1 cm cells.
std::uint64_t pack(const Eigen::Vector3i& c) {
  const auto coord = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
  return coord(c.x()) << 42 | coord(c.y()) << 21 | coord(c.z());
}

}  // namespace

Eigen::Vector3i SurfaceGrid::cell(const Eigen::Vector3d& p) const {
  return (p / cell_).array().floor().cast<int>();
}

std::uint64_t SurfaceGrid::key(const Eigen::Vector3d& p) const { return pack(cell(p)); }

void SurfaceGrid::clear() { entries_.clear(); }

void SurfaceGrid::add(const Eigen::Vector3d& point, std::uint32_t frame) {
  entries_.push_back({point.cast<float>(), frame, key(point)});
}

void SurfaceGrid::build() {
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  keys_.clear();
  starts_.clear();
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (i == 0 || entries_[i].key != entries_[i - 1].key) {
      keys_.push_back(entries_[i].key);
      starts_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  starts_.push_back(static_cast<std::uint32_t>(entries_.size()));
}

SurfaceGrid::Span SurfaceGrid::span(const Eigen::Vector3i& c) const {
  Span s;
  s.low = c.cast<double>() * cell_;
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), pack(c));
  if (it != keys_.end() && *it == pack(c)) {
    const auto k = static_cast<std::size_t>(it - keys_.begin());
    s.begin = starts_[k];
    s.end = starts_[k + 1];
  }
  return s;
}

void SurfaceGrid::patches(const std::vector<PatchPoint>& queries, const PatchQuery& query, ThreadPool& pool,
                          std::vector<std::optional<PlanePatch>>& out) {
  out.assign(queries.size(), std::nullopt);
  query_keys_.resize(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) query_keys_[i] = key(queries[i].point);
  order_.resize(queries.size());
  std::iota(order_.begin(), order_.end(), 0U);
  std::sort(order_.begin(), order_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return query_keys_[a] < query_keys_[b]; });
  groups_.clear();
  for (std::size_t i = 0; i < order_.size(); ++i) {
    if (i == 0 || query_keys_[order_[i]] != query_keys_[order_[i - 1]])
      groups_.push_back(static_cast<std::uint32_t>(i));
  }
  groups_.push_back(static_cast<std::uint32_t>(order_.size()));
  // A few chunks per thread: cells differ in cost, and one lock per chunk is nothing.
  const std::size_t cells = groups_.size() - 1;
  const std::size_t chunks = std::min(cells, static_cast<std::size_t>(pool.size()) * 8);
  pool.parallel_for(chunks, [&](std::size_t c) {
    for (std::size_t g = c * cells / chunks; g < (c + 1) * cells / chunks; ++g)
      patches_of_cell(g, queries, query, out);
  });
}

void SurfaceGrid::patches_of_cell(std::size_t group, const std::vector<PatchPoint>& queries,
                                  const PatchQuery& q, std::vector<std::optional<PlanePatch>>& out) const {
  const Eigen::Vector3i c = cell(queries[order_[groups_[group]]].point);
  std::array<Span, kSpans> spans;
  int n = 0;
  for (int dx = -kReach; dx <= kReach; ++dx) {
    for (int dy = -kReach; dy <= kReach; ++dy) {
      for (int dz = -kReach; dz <= kReach; ++dz) spans[n++] = span(c + Eigen::Vector3i(dx, dy, dz));
    }
  }
  for (std::uint32_t i = groups_[group]; i < groups_[group + 1]; ++i)
    out[order_[i]] = patch(queries[order_[i]], spans.data(), q);
}

std::optional<PlanePatch> SurfaceGrid::patch(const PatchPoint& p, const Span* spans,
                                             const PatchQuery& q) const {
  const double r2 = radius_ * radius_;
  // Scalar sums of the relative coordinates (well conditioned) and the six distinct
  // products: the compiler keeps them in registers, an Eigen 3x3 it would not.
  double sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  int n = 0;
  for (int s = 0; s < kSpans; ++s) {
    const Span& span = spans[s];
    if (span.begin == span.end) continue;
    // Cells wholly beyond the radius are skipped without reading their points.
    const Eigen::Vector3d gap =
        (span.low - p.point).cwiseMax(p.point - span.low - Eigen::Vector3d::Constant(cell_)).cwiseMax(0.0);
    if (gap.squaredNorm() > r2) continue;
    for (std::uint32_t i = span.begin; i < span.end; ++i) {
      const Entry& e = entries_[i];
      const std::uint32_t apart = e.frame > p.frame ? e.frame - p.frame : p.frame - e.frame;
      if (apart < q.gap) continue;
      const double dx = e.point.x() - p.point.x(), dy = e.point.y() - p.point.y(),
                   dz = e.point.z() - p.point.z();
      if (dx * dx + dy * dy + dz * dz > r2) continue;
      sx += dx, sy += dy, sz += dz;
      xx += dx * dx, xy += dx * dy, xz += dx * dz, yy += dy * dy, yz += dy * dz, zz += dz * dz;
      ++n;
    }
  }
  const Eigen::Vector3d sum(sx, sy, sz);
  Eigen::Matrix3d outer;
  outer << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  if (n < q.min_points) return std::nullopt;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  // Two spread directions (not one profile's line) and a thin third.
  if (!(l(1) > r2 / 100) || l(0) > q.planarity * l(1)) return std::nullopt;
  return PlanePatch{p.point + mean, eig.eigenvectors().col(0)};
}

}  // namespace omniprof::calib
