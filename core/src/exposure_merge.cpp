// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/exposure_merge.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "omniprof/core/errors.hpp"

namespace omniprof {

void merge_exposures(std::span<const Profile* const> cycle, Profile& out) {
  if (cycle.empty() || cycle.size() > kMaxExposureCycle) {
    throw ConfigError("exposure.cycle", "a merged profile takes 1 to 5 exposures");
  }
  // Lowest exposure first, so the first unsaturated peak met on a ray is the winner.
  std::array<const Profile*, kMaxExposureCycle> sorted{};
  std::copy(cycle.begin(), cycle.end(), sorted.begin());
  const auto n = cycle.size();
  std::stable_sort(
      sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n),
      [](const Profile* a, const Profile* b) { return a->frame.exposure_us < b->frame.exposure_us; });
  std::array<std::size_t, kMaxExposureCycle> next{};  // cursor into each profile's peaks

  out.frame = cycle.front()->frame;
  out.rays_total = cycle.front()->rays_total;
  out.rays_in_fan = cycle.front()->rays_in_fan;
  out.peaks.clear();
  for (;;) {
    // The smallest ray any profile still has a peak on.
    std::int32_t ray = std::numeric_limits<std::int32_t>::max();
    for (std::size_t k = 0; k < n; ++k) {
      if (next[k] < sorted[k]->peaks.size()) ray = std::min(ray, sorted[k]->peaks[next[k]].ray);
    }
    if (ray == std::numeric_limits<std::int32_t>::max()) break;
    const Peak* best = nullptr;
    for (std::size_t k = 0; k < n; ++k) {
      if (next[k] >= sorted[k]->peaks.size() || sorted[k]->peaks[next[k]].ray != ray) continue;
      const Peak& p = sorted[k]->peaks[next[k]++];
      if (best == nullptr || (best->saturated && !p.saturated)) best = &p;
    }
    out.peaks.push_back(*best);
  }
  out.rays_with_peak = static_cast<int>(out.peaks.size());
  out.rays_without_peak = std::max(0, out.rays_in_fan - out.rays_with_peak);
  out.saturated = static_cast<int>(
      std::count_if(out.peaks.begin(), out.peaks.end(), [](const Peak& p) { return p.saturated; }));
  out.ambiguous = static_cast<int>(
      std::count_if(out.peaks.begin(), out.peaks.end(), [](const Peak& p) { return p.ambiguous; }));
}

}  // namespace omniprof
