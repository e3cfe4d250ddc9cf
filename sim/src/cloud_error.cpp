// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/sim/cloud_error.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "omniprof/core/errors.hpp"

namespace omniprof {

CloudError evaluate_cloud(std::span<const CloudPoint> points, const SceneTruth& truth) {
  std::unordered_map<std::uint64_t, std::size_t> position;  // frame index -> truth frame
  const auto& frames = truth.frames();
  for (std::size_t i = 0; i < frames.size(); ++i) position.emplace(frames[i].index, i);
  const bool one_scene = truth.scenes().size() <= 1;

  CloudError e;
  e.points = points.size();
  std::vector<double> d(points.size());
  std::vector<std::uint64_t> per_frame(frames.size(), 0);
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const auto it = position.find(p.frame);
    if (it == position.end()) {
      throw ConfigError("frame", "the cloud has points of frame " + std::to_string(p.frame) +
                                     ", which the truth does not describe");
    }
    ++per_frame[it->second];
    const Eigen::Vector3d w(p.x, p.y, p.z);
    d[i] = one_scene ? truth.distance(w) : truth.distance(w, it->second);
    sum += d[i];
    sum2 += d[i] * d[i];
  }
  if (!d.empty()) {
    const auto n = static_cast<double>(d.size());
    e.mean = sum / n;
    e.rms = std::sqrt(sum2 / n);
    const auto quantile = [&](double q) {
      const auto k = static_cast<std::size_t>(std::min(n - 1, std::floor(q * (n - 1) + 0.5)));
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
      return d[k];
    };
    e.median = quantile(0.5);
    e.p95 = quantile(0.95);
    e.p99 = quantile(0.99);
    e.max = *std::max_element(d.begin(), d.end());
  }
  double coverage_sum = 0;
  e.min_coverage = 1.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].rays_visible <= 0) continue;
    const double c = static_cast<double>(per_frame[i]) / frames[i].rays_visible;
    ++e.frames;
    coverage_sum += c;
    e.min_coverage = std::min(e.min_coverage, c);
    if (c < 0.99) ++e.frames_below_99;
  }
  if (e.frames > 0) {
    e.mean_coverage = coverage_sum / static_cast<double>(e.frames);
  } else {
    e.min_coverage = 0;
  }
  return e;
}

}  // namespace omniprof
