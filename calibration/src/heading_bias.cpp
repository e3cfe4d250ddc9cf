// SPDX-License-Identifier: BSD-3-Clause
#include "heading_bias.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace omniprof::calib {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSignificance = 3;        // sigmas a bias must exceed to be removed
constexpr std::size_t kWallPoints = 4000;  // at most, a wall

struct WallPoint {
  std::size_t profile;
  Eigen::Vector3d base;  // base frame
};
using Wall = std::vector<WallPoint>;

std::vector<double> travelled(const std::vector<ScanProfile>& profiles) {
  std::vector<double> s(profiles.size(), 0.0);
  for (std::size_t k = 1; k < profiles.size(); ++k) {
    s[k] =
        s[k - 1] + (profiles[k].world_base.translation() - profiles[k - 1].world_base.translation()).norm();
  }
  return s;
}

double heading(const Eigen::Isometry3d& t) { return std::atan2(t.linear()(1, 0), t.linear()(0, 0)); }

// Profile ranges [first, last), at least min_leg long, whose odometry heading stays within
// the band of the range's first: the stretches between turns (a robot wandering between
// the walls stays within it).
std::vector<std::pair<std::size_t, std::size_t>> straight_legs(const std::vector<ScanProfile>& profiles,
                                                               const std::vector<double>& s,
                                                               const HeadingBiasSettings& settings) {
  std::vector<std::pair<std::size_t, std::size_t>> legs;
  for (std::size_t k = 0; k < profiles.size();) {
    const double start = heading(profiles[k].world_base);
    std::size_t end = k + 1;
    while (end < profiles.size() &&
           std::abs(std::remainder(heading(profiles[end].world_base) - start, 2 * std::numbers::pi)) <
               settings.leg_band_deg * kDeg) {
      ++end;
    }
    if (s[end - 1] - s[k] >= settings.min_leg) {
      legs.emplace_back(k, end);
      k = end;
    } else {
      ++k;
    }
  }
  return legs;
}

// A leg's wall points, left and right: where the profile runs vertically (its tangent
// between the neighbouring points within 5 degrees of the base's z) away from the axis.
std::array<Wall, 2> leg_walls(const std::vector<ScanProfile>& profiles,
                              std::pair<std::size_t, std::size_t> leg, const Eigen::Isometry3d& base_sensor) {
  std::array<Wall, 2> walls;
  for (std::size_t k = leg.first; k < leg.second; ++k) {
    const auto& points = profiles[k].points;
    for (std::size_t i = 1; i + 1 < points.size(); ++i) {
      const Eigen::Vector3d t = base_sensor.linear() * (points[i + 1] - points[i - 1]).cast<double>();
      const Eigen::Vector3d q = base_sensor * points[i].cast<double>();
      if (t.norm() > 0.1 || std::abs(t.z()) < 0.996 * t.norm() || std::abs(q.y()) < 0.2) continue;
      walls[q.y() > 0 ? 0 : 1].push_back({k, q});
    }
  }
  return walls;
}

// Squared distances of 2-D points to their best-fit line.
void line_residuals(const std::vector<Eigen::Vector2d>& xy, const std::vector<std::size_t>& use,
                    std::vector<double>& r2) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i : use) mean += xy[i];
  mean /= static_cast<double>(use.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t i : use) cov += (xy[i] - mean) * (xy[i] - mean).transpose();
  const Eigen::Vector2d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(0);
  r2.resize(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) r2[i] = std::pow(normal.dot(xy[i] - mean), 2);
}

// Sum of squares of the wall's `keep` fraction nearest its line, and that count: the line
// is fitted to all points, then twice to the nearest (pillars, doors and niches stand off
// the wall).
std::pair<double, std::size_t> trimmed_line_cost(const std::vector<Eigen::Vector2d>& xy, double keep) {
  std::vector<std::size_t> use(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) use[i] = i;
  std::vector<double> r2, sorted;
  const std::size_t n =
      std::max<std::size_t>(3, static_cast<std::size_t>(keep * static_cast<double>(xy.size())));
  for (int round = 0; round < 3; ++round) {
    line_residuals(xy, use, r2);
    sorted = r2;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n - 1), sorted.end());
    const double limit = sorted[n - 1];
    use.clear();
    for (std::size_t i = 0; i < xy.size() && use.size() < n; ++i)
      if (r2[i] <= limit) use.push_back(i);
  }
  double sum = 0;
  for (std::size_t i : use) sum += r2[i];
  return {sum, use.size()};
}

// The odometry increments between profiles, taken once: every cost evaluation integrates
// them again with another bias.
struct Increments {
  Eigen::Isometry3d first;
  std::vector<Eigen::Isometry3d> steps;  // from profile k - 1 to k
  std::vector<double> lengths;

  explicit Increments(const std::vector<ScanProfile>& profiles) : first(profiles.front().world_base) {
    for (std::size_t k = 1; k < profiles.size(); ++k) {
      steps.push_back(profiles[k - 1].world_base.inverse() * profiles[k].world_base);
      lengths.push_back(steps.back().translation().norm());
    }
  }

  std::vector<Eigen::Isometry3d> integrate(double rad_per_m) const {
    std::vector<Eigen::Isometry3d> out{first};
    out.reserve(steps.size() + 1);
    for (std::size_t k = 0; k < steps.size(); ++k) {
      Eigen::Isometry3d step = steps[k];
      step.linear() =
          Eigen::AngleAxisd(-rad_per_m * lengths[k], Eigen::Vector3d::UnitZ()).toRotationMatrix() *
          step.linear();
      out.push_back(out.back() * step);
    }
    return out;
  }
};

class WallCost {
 public:
  WallCost(const std::vector<ScanProfile>& profiles, std::vector<Wall> walls, double keep)
      : increments_(profiles), walls_(std::move(walls)), keep_(keep) {}

  // Mean squared distance of the kept wall points to their lines with `bias` removed.
  double operator()(double bias, std::size_t* count = nullptr) const {
    const auto poses = increments_.integrate(bias);
    double sum = 0;
    std::size_t n = 0;
    std::vector<Eigen::Vector2d> xy;
    for (const Wall& wall : walls_) {
      xy.clear();
      for (const WallPoint& p : wall) xy.push_back((poses[p.profile] * p.base).head<2>());
      const auto [s, k] = trimmed_line_cost(xy, keep_);
      sum += s;
      n += k;
    }
    if (count) *count = n;
    return n > 0 ? sum / static_cast<double>(n) : 0.0;
  }

 private:
  Increments increments_;
  std::vector<Wall> walls_;
  double keep_;
};

// The least cost over [-limit, limit]: a grid (the cost is not convex far from the truth,
// where trimming picks other points), then golden sections around the best node.
double minimise(const WallCost& cost, double limit) {
  const double step = 0.1 * kDeg;
  double best = 0, best_cost = cost(0);
  for (double b = -limit; b <= limit + 1e-12; b += step) {
    const double c = cost(b);
    if (c < best_cost) best = b, best_cost = c;
  }
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = best - step, d = best + step;
  double x1 = d - g * (d - a), x2 = a + g * (d - a);
  double c1 = cost(x1), c2 = cost(x2);
  while (d - a > 1e-6 * kDeg) {
    if (c1 < c2) {
      d = x2, x2 = x1, c2 = c1, x1 = d - g * (d - a), c1 = cost(x1);
    } else {
      a = x1, x1 = x2, c1 = c2, x2 = a + g * (d - a), c2 = cost(x2);
    }
  }
  return (a + d) / 2;
}

}  // namespace

std::vector<Eigen::Isometry3d> remove_heading_bias(const std::vector<ScanProfile>& profiles,
                                                   double rad_per_m) {
  if (profiles.empty()) return {};
  return Increments(profiles).integrate(rad_per_m);
}

HeadingBiasReport estimate_heading_bias(const std::vector<ScanProfile>& profiles,
                                        const Eigen::Isometry3d& base_sensor,
                                        const HeadingBiasSettings& settings) {
  HeadingBiasReport report;
  std::vector<Wall> walls;
  for (const auto& leg : straight_legs(profiles, travelled(profiles), settings)) {
    for (Wall& w : leg_walls(profiles, leg, base_sensor)) {
      if (w.size() < 100) continue;
      // A few thousand points tell a wall's line (the cost is evaluated a hundred times).
      const std::size_t stride = (w.size() + kWallPoints - 1) / kWallPoints;
      Wall kept;
      for (std::size_t i = 0; i < w.size(); i += stride) kept.push_back(w[i]);
      walls.push_back(std::move(kept));
    }
  }
  report.walls = static_cast<int>(walls.size());
  if (walls.empty()) return report;
  // A profile's points on a wall share its pose's error: they count as one observation.
  std::size_t observations = 0;
  for (const Wall& w : walls) {
    for (std::size_t i = 0; i < w.size(); ++i) observations += i == 0 || w[i].profile != w[i - 1].profile;
  }
  const WallCost cost(profiles, std::move(walls), settings.keep);
  const double limit = settings.max_bias_deg * kDeg;
  const double bias = minimise(cost, limit);
  const double before = cost(0);
  const double after = cost(bias, &report.points);
  // The cost's curvature: a mean square over n observations, so one sigma raises n * cost
  // by one residual variance.
  const double h = 0.01 * kDeg;
  const double curvature = (cost(bias + h) + cost(bias - h) - 2 * after) / (h * h);
  const double sigma =
      curvature > 0 ? std::sqrt(2 * after / (static_cast<double>(observations) * curvature)) : limit;
  report.deg_per_m = bias / kDeg;
  report.sigma_deg_per_m = sigma / kDeg;
  report.rms_before = std::sqrt(before);
  report.rms_after = std::sqrt(after);
  // Removed only when the walls tell it apart from none, and not found at the search's edge.
  report.applied = std::abs(bias) > kSignificance * sigma && std::abs(bias) < limit - 0.05 * kDeg;
  return report;
}

}  // namespace omniprof::calib
