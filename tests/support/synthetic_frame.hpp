// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Test frames with a laser line of exactly known radius on every ray: the intensity is a
// function of (r, phi) about the given centre, so the truth along ray phi_i is line.radius(phi_i).
#include <cstdint>
#include <functional>
#include <vector>

#include "omniprof/core/frame.hpp"

namespace omniprof::test {

struct RingLine {
  std::function<double(double phi)> radius;  ///< pixels from the centre
  double sigma = 2.0;                        ///< Gaussian profile across the line, pixels
  double amplitude = 150.0;                  ///< grey levels over the background (8-bit scale)
};

struct SyntheticFrameSpec {
  int width = 640;
  int height = 480;
  int bit_depth = 8;    ///< 8: Mono8; 10, 12, 16: Mono16
  double scale = 1.0;   ///< every level (background, lines, noise) is multiplied by this
  int row_padding = 0;  ///< extra bytes at the end of each row
  double cx = 319.5;
  double cy = 239.5;
  double background = 5.0;
  double gradient_u = 0.0;  ///< background change per column
  double gradient_v = 0.0;  ///< background change per row
  double noise_sigma = 2.0;
  std::uint32_t seed = 1;
  std::vector<RingLine> lines;
  double spot_radius = 0.0;  ///< central self-reflection: a bright disc of this radius
  double spot_level = 0.0;
  double fill = -1.0;  ///< >= 0: every pixel has this value (before scaling)
};

/// Renders the spec, rounds and clips to the bit depth.
Frame render_synthetic(const SyntheticFrameSpec& spec);

/// A ring whose radius varies smoothly with phi, so the subpixel phase sweeps over the rays.
RingLine wavy_ring(double mean_radius, double sigma, double amplitude = 150.0);

/// The frame docs/performance.md times (bench_extract): wavy_ring(520, 2) about (cx, cy)
/// and the lens' saturated self-reflection inside r_min (a disc of 40 px at 200).
SyntheticFrameSpec benchmark_ring(int width, int height, double cx, double cy, std::uint32_t seed);

}  // namespace omniprof::test
