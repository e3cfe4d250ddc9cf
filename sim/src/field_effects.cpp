// SPDX-License-Identifier: BSD-3-Clause
#include "field_effects.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "omniprof/core/errors.hpp"
#include "omniprof/sim/simulation_config.hpp"

namespace omniprof {

void apply_conditions_preset(SimulationConfig& config, const std::string& name) {
  if (name == "clean") return;
  if (name != "field") throw ConfigError("conditions", "'" + name + "' is not one of clean, field");
  RenderSettings& r = config.render;
  r.read_noise = 2.5;
  // Sharp on the walls (radius ~550 px in the corridor), wider than 2 sigma = 4 px towards the ceiling
  // corners.
  r.focus_radius = 560;
  r.defocus_rate = 0.012;
  FieldConditions& f = r.conditions;
  f.speckle = {0.3, 3.0};
  f.ambient_light = {30, 30, 90, 60, 20, 1.0, 90};
  f.reflections = {0.45, 24, 40, 120, 8, 230};
  f.reflectivity = {0.2, 4.0, 0.5, 0.1};
  f.motion_blur = 2.0;
  f.defects = {1e-4, 5e-5};
}

namespace sim {
namespace {

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// A roughly normal value of unit variance from a hash (sum of four uniforms).
double hashed_normal(std::uint64_t h) {
  double sum = 0;
  for (int k = 0; k < 4; ++k) sum += static_cast<double>((h >> (16 * k)) & 0xFFFFU) / 65535.0;
  return (sum - 2.0) * std::sqrt(3.0);
}

}  // namespace

std::uint64_t hash_mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

FieldEffects::FieldEffects(const FieldConditions& conditions, double fan_start, double fan_width,
                           std::size_t pixels, std::uint64_t seed)
    : conditions_(conditions), fan_start_(fan_start), fan_width_(fan_width) {
  const auto count = [&](double fraction) {
    return static_cast<std::size_t>(std::llround(fraction * static_cast<double>(pixels)));
  };
  hot_.resize(count(conditions.defects.hot_fraction));
  dead_.resize(count(conditions.defects.dead_fraction));
  std::uint64_t k = 0;
  for (auto& i : hot_) i = hash_mix(seed ^ 0x686F74ULL, k++) % pixels;
  for (auto& i : dead_) i = hash_mix(seed ^ 0x646561ULL, k++) % pixels;
}

void FieldEffects::set_frame(double drive_x, std::uint64_t frame_seed) {
  drive_x_ = drive_x;
  frame_seed_ = frame_seed;
}

double FieldEffects::reflectivity(double psi) const {
  const auto& r = conditions_.reflectivity;
  if (r.dark == 1 && r.bright == 1) return 1.0;
  // Stretch n covers a third of the fan, a different third each period, with 3-degree soft sides.
  const double n = std::floor(drive_x_ / r.period);
  const double p = drive_x_ - n * r.period;
  const auto in_third = [&](double third) {
    const double a = third * fan_width_ / 3;
    const double soft = 3.0 * std::numbers::pi / 180;
    return smoothstep(a - soft, a, psi) *
           (1 - smoothstep(a + fan_width_ / 3, a + fan_width_ / 3 + soft, psi));
  };
  const auto third_of = [](double m) { return m - 3 * std::floor(m / 3); };
  if (p < r.length) return 1 + (r.dark - 1) * in_third(third_of(n));
  if (p >= r.period / 2 && p < r.period / 2 + r.length) return 1 + (r.bright - 1) * in_third(third_of(n + 1));
  return 1.0;
}

double FieldEffects::speckle(double arc) const {
  const auto& s = conditions_.speckle;
  if (s.contrast <= 0) return 1.0;
  const double x = arc / s.correlation;
  const double i = std::floor(x);
  const double w = smoothstep(0, 1, x - i);
  const auto knot = [&](double j) {
    return hashed_normal(hash_mix(frame_seed_, static_cast<std::uint64_t>(j + 1e6)));
  };
  // The blend of two independent knots has about 0.63 of their variance.
  const double g = ((1 - w) * knot(i) + w * knot(i + 1)) / 0.79;
  return std::max(0.0, 1 + s.contrast * g);
}

double FieldEffects::line_factor(double psi, double arc) const { return reflectivity(psi) * speckle(arc); }

double FieldEffects::ghost_weight(double phi) const {
  const auto& r = conditions_.reflections;
  const double deg = 180 / std::numbers::pi;
  double a = phi * deg;
  a -= 360 * std::floor((a - r.ghost_start_deg + 180) / 360);  // into [start - 180, start + 180)
  return smoothstep(r.ghost_start_deg - 3, r.ghost_start_deg, a) *
         (1 - smoothstep(r.ghost_end_deg, r.ghost_end_deg + 3, a));
}

}  // namespace sim
}  // namespace omniprof
