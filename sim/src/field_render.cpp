// SPDX-License-Identifier: BSD-3-Clause
// The field conditions FrameRenderer draws on top of the laser line: motion blur, lamp
// patches, glints and the sensor defects (docs/simulation.md, "Field conditions").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "frame_renderer.hpp"

namespace omniprof::sim {
namespace {

constexpr int kBlurTaps = 5;

double uniform(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

}  // namespace

double FrameRenderer::blurred_line_value(const LaserProfile& profile, double u, double v) const {
  const double blur = settings_.conditions.motion_blur;
  if (blur <= 0) return line_value(profile, u, v);
  // The line sweeps `blur` pixels of arc during the exposure: average it over that arc.
  const double x = u - truth_.center.x();
  const double y = v - truth_.center.y();
  const double r = std::max(std::hypot(x, y), 1.0);
  double sum = 0;
  for (int k = 0; k < kBlurTaps; ++k) {
    const double a = (static_cast<double>(k) / (kBlurTaps - 1) - 0.5) * blur / r;
    const double c = std::cos(a);
    const double s = std::sin(a);
    sum += line_value(profile, truth_.center.x() + c * x - s * y, truth_.center.y() + s * x + c * y);
  }
  return sum / kBlurTaps;
}

// Adds value(u, v) (8-bit scale) into the line layer over a pixel rectangle, inside the rim.
void FrameRenderer::add_patch(int u0, int v0, int u1, int v1, const auto& value) {
  u0 = std::max(u0, 0);
  v0 = std::max(v0, 0);
  u1 = std::min(u1, width_ - 1);
  v1 = std::min(v1, height_ - 1);
  if (u0 > u1 || v0 > v1) return;
  mark_square(0.5 * (u0 + u1), 0.5 * (v0 + v1), 0.5 * std::max(u1 - u0, v1 - v0) + 1);
  const auto w = static_cast<std::size_t>(width_);
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const double add = value(u, v);
      if (add <= 0) continue;
      const double cover = rim_coverage(u - rim_.center.x(), v - rim_.center.y());
      line_[static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u)] +=
          static_cast<float>(add * scale_ * cover);
    }
  }
}

void FrameRenderer::draw_lamps(double drive_x) {
  const auto& a = settings_.conditions.ambient_light;
  if (a.lamp_level <= 0) return;
  const double rim = std::max(rim_.major, rim_.minor);
  const double phi = a.lamp_phi_deg * std::numbers::pi / 180;
  const double reach = a.lamp_radius + 4 * a.lamp_edge;
  // Lamps every lamp_spacing metres; the image of one sweeps outwards past the line as it
  // comes level with the laser plane (d = 0) and leaves the mirror beyond a few metres.
  const double first = std::ceil((drive_x - 4.0) / a.lamp_spacing);
  for (double j = first; j * a.lamp_spacing <= drive_x + 4.0; ++j) {
    const double d = j * a.lamp_spacing - drive_x;
    const double r = rim * (0.78 + 0.3 * std::tanh(d / 1.2));
    if (r - reach > rim) continue;
    const double uc = truth_.center.x() + r * std::cos(phi);
    const double vc = truth_.center.y() + r * std::sin(phi);
    add_patch(static_cast<int>(uc - reach), static_cast<int>(vc - reach), static_cast<int>(uc + reach),
              static_cast<int>(vc + reach), [&](int u, int v) {
                return a.lamp_level * edge_coverage(std::hypot(u - uc, v - vc) - a.lamp_radius, a.lamp_edge);
              });
  }
}

void FrameRenderer::draw_glints(const LaserProfile& profile, std::uint64_t seed) {
  const auto& g = settings_.conditions.reflections;
  const auto& samples = profile.samples();
  if (g.glints <= 0 || samples.empty()) return;
  for (int k = 0; k < g.glints; ++k) {
    const std::uint64_t h = hash_mix(seed ^ 0x676C696EULL, static_cast<std::uint64_t>(k));
    const LineSample& s = samples[h % samples.size()];
    if (s.label < 0) continue;
    // A short specular streak along the arc, 12 to 40 px off the line on either side.
    const double side = (hash_mix(h, 1) & 1U) != 0 ? 1.0 : -1.0;
    const double r = s.radius + side * (12 + 28 * uniform(hash_mix(h, 2)));
    const double phi = profile.fan_start() + s.psi;
    const double uc = truth_.center.x() + r * std::cos(phi);
    const double vc = truth_.center.y() + r * std::sin(phi);
    const double c = std::cos(phi);
    const double sn = std::sin(phi);
    add_patch(static_cast<int>(uc - 8), static_cast<int>(vc - 8), static_cast<int>(uc + 8),
              static_cast<int>(vc + 8), [&](int u, int v) {
                const double dr = c * (u - uc) + sn * (v - vc);
                const double dt = -sn * (u - uc) + c * (v - vc);
                return g.glint_level * std::exp(-0.5 * (dr * dr + dt * dt / 4.0));
              });
  }
}

void FrameRenderer::apply_defects(std::uint8_t* data, std::ptrdiff_t stride) const {
  const auto put = [&](std::size_t i, int value) {
    const std::size_t u = i % static_cast<std::size_t>(width_);
    const std::size_t v = i / static_cast<std::size_t>(width_);
    std::uint8_t* row = data + static_cast<std::ptrdiff_t>(v) * stride;
    if (settings_.bit_depth == 8) {
      row[u] = static_cast<std::uint8_t>(value);
    } else {
      const auto q = static_cast<std::uint16_t>(value);
      std::memcpy(row + 2 * u, &q, 2);
    }
  };
  for (const std::size_t i : effects_.hot()) put(i, max_value_ * 9 / 10);
  for (const std::size_t i : effects_.dead()) put(i, 0);
}

}  // namespace omniprof::sim
