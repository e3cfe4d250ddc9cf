// SPDX-License-Identifier: BSD-3-Clause
#include "synthetic_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

namespace omniprof::test {

Frame render_synthetic(const SyntheticFrameSpec& spec) {
  const bool mono8 = spec.bit_depth == 8;
  const int bpp = mono8 ? 1 : 2;
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(spec.width) * bpp + spec.row_padding;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(stride) * spec.height, 0xAB);
  const double max_value = std::ldexp(1.0, spec.bit_depth) - 1.0;
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> noise(0.0, spec.noise_sigma);
  for (int v = 0; v < spec.height; ++v) {
    for (int u = 0; u < spec.width; ++u) {
      double value = spec.fill;
      if (value < 0) {
        const double dx = u - spec.cx;
        const double dy = v - spec.cy;
        const double r = std::hypot(dx, dy);
        const double phi = std::atan2(dy, dx);
        value = spec.background + spec.gradient_u * u + spec.gradient_v * v;
        for (const RingLine& line : spec.lines) {
          const double d = (r - line.radius(phi)) / line.sigma;
          if (std::abs(d) < 8) value += line.amplitude * std::exp(-0.5 * d * d);
        }
        if (r < spec.spot_radius) value += spec.spot_level;
        if (spec.noise_sigma > 0) value += noise(rng);
      }
      const double level = std::clamp(std::round(value * spec.scale), 0.0, max_value);
      std::uint8_t* row = pixels.data() + v * stride;
      if (mono8) {
        row[u] = static_cast<std::uint8_t>(level);
      } else {
        const auto word = static_cast<std::uint16_t>(level);
        std::memcpy(row + 2 * u, &word, 2);
      }
    }
  }
  FrameView layout;
  layout.width = spec.width;
  layout.height = spec.height;
  layout.stride = stride;
  layout.format = mono8 ? PixelFormat::Mono8 : PixelFormat::Mono16;
  layout.bit_depth = spec.bit_depth;
  return Frame(std::move(pixels), layout, FrameInfo{});
}

RingLine wavy_ring(double mean_radius, double sigma, double amplitude) {
  RingLine line;
  line.radius = [mean_radius](double phi) {
    return mean_radius + 3.7 * std::cos(2.0 * phi + 0.3) + 1.3 * std::sin(5.0 * phi);
  };
  line.sigma = sigma;
  line.amplitude = amplitude;
  return line;
}

SyntheticFrameSpec benchmark_ring(int width, int height, double cx, double cy, std::uint32_t seed) {
  SyntheticFrameSpec spec;
  spec.width = width;
  spec.height = height;
  spec.cx = cx;
  spec.cy = cy;
  spec.seed = seed;
  spec.lines = {wavy_ring(520.0, 2.0)};
  spec.spot_radius = 40;
  spec.spot_level = 200;
  return spec;
}

}  // namespace omniprof::test
