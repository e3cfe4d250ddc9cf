// SPDX-License-Identifier: BSD-3-Clause
#include "surface_grid.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>

#include "omniprof/core/thread_pool.hpp"

namespace omniprof::calib {
namespace {

// 21 bits a coordinate: +-10 km at 1 cm cells.
std::uint64_t pack(const Eigen::Vector3i& c) {
  const auto coord = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
  return coord(c.x()) << 42 | coord(c.y()) << 21 | coord(c.z());
}

// Eight float lanes: one AVX2 register in add_cells' AVX2 clone, two SSE ones otherwise;
// the same operations either way (no fused multiply-add), so the same sums.
using Lanes [[gnu::vector_size(32)]] = float;
constexpr int kLanes = 8;

// The lanes from p on (through a reference: a 32-byte vector returned by value would
// pass differently in the two clones).
[[gnu::always_inline]] inline void load(Lanes& v, const float* p) { std::memcpy(&v, p, sizeof v); }

// The lanes summed in one fixed order, in double.
[[gnu::always_inline]] inline double lane_sum(const Lanes& v) {
  double s = 0;
  for (int i = 0; i < kLanes; ++i) s += v[i];
  return s;
}

}  // namespace

Eigen::Vector3i SurfaceGrid::cell(const Eigen::Vector3d& p) const {
  return (p / cell_).array().floor().cast<int>();
}

std::uint64_t SurfaceGrid::key(const Eigen::Vector3d& p) const { return pack(cell(p)); }

void SurfaceGrid::clear() { entries_.clear(); }

void SurfaceGrid::add(const Eigen::Vector3d& point, std::uint32_t frame) {
  entries_.push_back({point, frame, key(point)});
}

void SurfaceGrid::build() {
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
  keys_.clear();
  starts_.clear();
  xs_.clear();
  ys_.clear();
  zs_.clear();
  frames_.clear();
  Eigen::Vector3d low = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (i == 0 || entries_[i].key != entries_[i - 1].key) {
      pad();
      keys_.push_back(entries_[i].key);
      starts_.push_back(static_cast<std::uint32_t>(xs_.size()));
      low = cell(entries_[i].point).cast<double>() * cell_;
    }
    const Eigen::Vector3f local = (entries_[i].point - low).cast<float>();
    xs_.push_back(local.x());
    ys_.push_back(local.y());
    zs_.push_back(local.z());
    frames_.push_back(static_cast<float>(entries_[i].frame));
  }
  pad();
  starts_.push_back(static_cast<std::uint32_t>(xs_.size()));
}

// Fills the last cell up to a multiple of eight (add_cells' lanes) with points no radius reaches.
void SurfaceGrid::pad() {
  while (xs_.size() % kLanes != 0) {
    xs_.push_back(1e30F);
    ys_.push_back(0);
    zs_.push_back(0);
    frames_.push_back(0);
  }
}

int SurfaceGrid::occupied_around(const Eigen::Vector3i& c, Span* out) const {
  int n = 0;
  for (int dx = -kReach; dx <= kReach; ++dx) {
    for (int dy = -kReach; dy <= kReach; ++dy) {
      // A column's cells differ in z only, the lowest bits of their keys: one search a column.
      const Eigen::Vector3i first = c + Eigen::Vector3i(dx, dy, -kReach);
      const std::uint64_t last = pack(c + Eigen::Vector3i(dx, dy, kReach));
      for (auto it = std::lower_bound(keys_.begin(), keys_.end(), pack(first));
           it != keys_.end() && *it <= last; ++it) {
        const auto k = static_cast<std::size_t>(it - keys_.begin());
        const int z = first.z() + static_cast<int>(*it - pack(first));
        out[n++] = {starts_[k], starts_[k + 1], Eigen::Vector3d(first.x(), first.y(), z) * cell_};
      }
    }
  }
  return n;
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
  const int n = occupied_around(c, spans.data());
  for (std::uint32_t i = groups_[group]; i < groups_[group + 1]; ++i)
    out[order_[i]] = patch(queries[order_[i]], {spans.data(), static_cast<std::size_t>(n)}, q);
}

// Sums over the points of a patch relative to its query point, per float lane: the query
// point is the origin whatever cell a point is in, so the lanes add up across cells, and
// are summed into doubles once a patch.
struct SurfaceGrid::Moments {
  Lanes sx{}, sy{}, sz{}, xx{}, xy{}, xz{}, yy{}, yz{}, zz{}, n{};
};

// A cell wholly beyond the radius of p: skipped without reading its points. Inlined into
// add_cells' clones too.
[[gnu::always_inline]] inline bool SurfaceGrid::beyond(const Span& span, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d gap =
      (span.low - p).cwiseMax(p - span.low - Eigen::Vector3d::Constant(cell_)).cwiseMax(0.0);
  return gap.squaredNorm() > radius_ * radius_;
}

// Eight points at a time (the cells are padded to eights), in float lanes: a cell's
// coordinates are local to its corner, so float keeps about 10 nm.
[[gnu::target_clones("avx2", "default")]] void SurfaceGrid::add_cells(std::span<const Span> cells,
                                                                      const PatchPoint& p,
                                                                      const PatchQuery& q, Moments& m) const {
  const auto r2 = static_cast<float>(radius_ * radius_);
  const auto frame = static_cast<float>(p.frame);
  const auto gap = static_cast<float>(q.gap);
  const auto reach = static_cast<float>(q.reach);
  const Lanes zero{};
  // Summed in a local copy: the compiler cannot tell that `m` does not alias the point
  // arrays, and would store all ten sums every eight points.
  Moments a = m;
  for (const Span& cell : cells) {
    if (beyond(cell, p.point)) continue;
    const Eigen::Vector3f at = (p.point - cell.low).cast<float>();
    for (std::uint32_t i = cell.begin; i < cell.end; i += kLanes) {
      Lanes x, y, z, f;
      load(x, &xs_[i]), load(y, &ys_[i]), load(z, &zs_[i]), load(f, &frames_[i]);
      const Lanes dx = x - at.x(), dy = y - at.y(), dz = z - at.z();
      const Lanes ahead = f - frame;
      const Lanes apart = ahead < 0 ? -ahead : ahead;
      const auto inside = (dx * dx + dy * dy + dz * dz <= r2) & (apart >= gap) & (apart <= reach);
      const Lanes mx = inside ? dx : zero, my = inside ? dy : zero, mz = inside ? dz : zero;
      a.sx += mx, a.sy += my, a.sz += mz, a.n += inside ? zero + 1.0F : zero;
      a.xx += mx * dx, a.xy += mx * dy, a.xz += mx * dz, a.yy += my * dy, a.yz += my * dz, a.zz += mz * dz;
    }
  }
  m = a;
}

void SurfaceGrid::members(const PatchPoint& p, const PatchQuery& q, std::vector<PatchMember>& out) const {
  out.clear();
  const auto r2 = static_cast<float>(radius_ * radius_);
  const auto frame = static_cast<float>(p.frame);
  const auto gap = static_cast<float>(q.gap);
  const auto reach = static_cast<float>(q.reach);
  std::array<Span, kSpans> spans;
  const int n = occupied_around(cell(p.point), spans.data());
  for (const Span& s : std::span<const Span>(spans.data(), static_cast<std::size_t>(n))) {
    if (beyond(s, p.point)) continue;
    // The same float arithmetic as add_cells, so that the members are the fitted points.
    const Eigen::Vector3f at = (p.point - s.low).cast<float>();
    for (std::uint32_t i = s.begin; i < s.end; ++i) {
      const Eigen::Vector3f local(xs_[i], ys_[i], zs_[i]);
      const float apart = std::abs(frames_[i] - frame);
      if ((local - at).squaredNorm() > r2 || apart < gap || apart > reach) continue;
      out.push_back({s.low + local.cast<double>(), static_cast<std::uint32_t>(frames_[i])});
    }
  }
}

std::optional<PlanePatch> SurfaceGrid::patch(const PatchPoint& p, std::span<const Span> cells,
                                             const PatchQuery& q) const {
  const double r2 = radius_ * radius_;
  Moments m;
  add_cells(cells, p, q, m);
  const Eigen::Vector3d sum(lane_sum(m.sx), lane_sum(m.sy), lane_sum(m.sz));
  const double xy = lane_sum(m.xy), xz = lane_sum(m.xz), yz = lane_sum(m.yz);
  Eigen::Matrix3d outer;
  outer << lane_sum(m.xx), xy, xz, xy, lane_sum(m.yy), yz, xz, yz, lane_sum(m.zz);
  const int n = static_cast<int>(lane_sum(m.n));
  if (n < q.min_points) return std::nullopt;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  // Two spread directions (not one profile's line) and a thin third.
  if (!(l(1) > r2 / 100) || l(0) > q.planarity * l(1)) return std::nullopt;
  return PlanePatch{p.point + mean, eig.eigenvectors().col(0)};
}

}  // namespace omniprof::calib
