// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The per-frame parts of the field conditions that shape the laser line itself:
// reflectivity stretches, speckle grain, the secondary reflection's extent, motion-blur
// taps and the fixed sensor defects (docs/simulation.md, "Field conditions").
#include <cstdint>
#include <vector>

#include "omniprof/sim/field_conditions.hpp"

namespace omniprof::sim {

/// Deterministic 64-bit mix of two words (SplitMix64 finaliser).
std::uint64_t hash_mix(std::uint64_t a, std::uint64_t b);

class FieldEffects {
 public:
  /// `fan_start`, `fan_width`: radians; `pixels`: width * height; `seed`: the simulation's.
  FieldEffects(const FieldConditions& conditions, double fan_start, double fan_width, std::size_t pixels,
               std::uint64_t seed);

  /// Selects the frame: `drive_x` metres travelled, `frame_seed` for the grain.
  void set_frame(double drive_x, std::uint64_t frame_seed);

  /// Factor on the line's peak at fan angle `psi` (radians from the fan start) and arc
  /// position `arc` (pixels along the line): reflectivity times speckle.
  double line_factor(double psi, double arc) const;
  /// 0..1 weight of the secondary reflection at image angle `phi` (radians).
  double ghost_weight(double phi) const;
  bool has_ghost() const { return conditions_.reflections.ghost_level > 0; }

  /// Pixel indices stuck hot and dead (fixed for the seed).
  const std::vector<std::size_t>& hot() const { return hot_; }
  const std::vector<std::size_t>& dead() const { return dead_; }

 private:
  double reflectivity(double psi) const;
  double speckle(double arc) const;

  FieldConditions conditions_;
  double fan_start_;
  double fan_width_;
  double drive_x_ = 0;
  std::uint64_t frame_seed_ = 0;
  std::vector<std::size_t> hot_;
  std::vector<std::size_t> dead_;
};

}  // namespace omniprof::sim
