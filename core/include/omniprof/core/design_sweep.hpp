// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The data behind the paper's Figures 5 and 6a: the maximum range error at d_MAX
// over a grid of trial (a, b), and the angular error against theta at the design.
#include <functional>
#include <optional>
#include <vector>

#include "omniprof/core/design.hpp"

namespace omniprof {

struct SweepOptions {
  /// Grid limits; by default the paper's (a 10..100 1/m, b 0.2..1.3 m), widened to
  /// hold the design point with a margin when it lies outside.
  std::optional<double> curvature_min, curvature_max;  ///< 1/m
  std::optional<double> baseline_min, baseline_max;    ///< m
  int curvature_steps = 361;                           ///< grid nodes along a
  int baseline_steps = 331;                            ///< grid nodes along b
  int theta_steps = 1441;                              ///< samples of theta over [0, 360] degrees
  /// Called before each row of the grid; may throw to abandon the sweep (Python: Ctrl-C).
  std::function<void()> check_interrupt;
};

/// Bounds of the sweep's grids: steps of each axis, and nodes of the (a, b) grid (8 bytes each).
constexpr int kMaxSweepSteps = 100'000;
constexpr long long kMaxSweepNodes = 16'000'000;

struct DesignSweep {
  DesignSpec spec;
  Design design;                  ///< compute_design(spec)
  std::vector<double> curvature;  ///< a at the grid nodes, 1/m, increasing
  std::vector<double> baseline;   ///< b at the grid nodes, m, increasing
  /// max_range_error_for(spec, a, b), metres; baseline.size() rows of curvature.size();
  /// NaN where the laser at d_MAX falls outside the mirror (not visible).
  std::vector<double> max_range_error;
  std::vector<double> theta_deg;        ///< 0..360
  std::vector<double> angle_error_deg;  ///< eq. 13 at d_MAX for each theta, degrees

  double error_at(std::size_t ib, std::size_t ia) const {
    return max_range_error[ib * curvature.size() + ia];
  }
};

/// Throws ConfigError for a specification compute_design rejects or bad options.
DesignSweep sweep_design(const DesignSpec& spec, const SweepOptions& options = {});

}  // namespace omniprof
