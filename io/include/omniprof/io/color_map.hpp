// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Perceptual colour maps for figures, point-cloud views (plot) and coloured PLY clouds.
#include "omniprof/io/rgb_image.hpp"

namespace omniprof {

enum class ColorMap {
  Viridis,  ///< perceptually uniform, colour-blind safe: the default
  Cividis,  ///< perceptually uniform, safe for deuteranopia
  Inferno,
  Magma,
  Plasma,
  Turbo,  ///< rainbow-like, high contrast, not uniform
  Grey,
};

/// Colour at t in [0, 1] (clamped; NaN gives the low end).
Rgb color_at(ColorMap map, double t);

}  // namespace omniprof
