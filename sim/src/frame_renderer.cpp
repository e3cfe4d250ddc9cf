// SPDX-License-Identifier: BSD-3-Clause
#include "frame_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace omniprof::sim {
namespace {

constexpr int kTile = 8;
constexpr double kCutoff = 6.0;  // line drawn out to this many sigmas

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

// Acklam's rational approximation of the inverse normal CDF, polished by one Newton step.
double inverse_normal_cdf(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  double x = 0;
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p > 1 - 0.02425) {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = normal_cdf(x) - p;
  return x - e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
}

// SplitMix64: tiny, fast and good enough for sensor noise; seeded per frame.
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
};

}  // namespace

double edge_coverage(double d, double sigma) {
  if (sigma <= 0.0) return std::clamp(0.5 - d, 0.0, 1.0);
  return normal_cdf(-d / sigma);
}

FrameRenderer::FrameRenderer(const SensorConfig& truth, const RenderSettings& settings, const Ellipse& rim,
                             double inside_level, std::uint64_t seed)
    : truth_(truth),
      settings_(settings),
      rim_(rim),
      width_(truth.camera.width),
      height_(truth.camera.height),
      scale_(((1 << settings.bit_depth) - 1) / 255.0),
      max_value_((1 << settings.bit_depth) - 1),
      effects_(settings.conditions, truth.fan_start_deg * std::numbers::pi / 180,
               (truth.fan_end_deg - truth.fan_start_deg) * std::numbers::pi / 180,
               static_cast<std::size_t>(truth.camera.width) * static_cast<std::size_t>(truth.camera.height),
               seed) {
  const double angle = rim.angle_deg * std::numbers::pi / 180.0;
  rim_cos_ = std::cos(angle);
  rim_sin_ = std::sin(angle);
  // The band of f = |x / axes| around 1 where the blurred edge is neither 0 nor 1.
  const double band = kCutoff * std::max(settings.edge_blur, 0.5) / (0.5 * std::min(rim.major, rim.minor));
  rim_inner2_ = std::pow(std::max(1.0 - band, 0.0), 2);
  rim_outer2_ = std::pow(1.0 + band, 2);
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  background_.resize(n);
  line_.assign(n, 0.0f);
  tiles_x_ = (width_ + kTile - 1) / kTile;
  tiles_y_ = (height_ + kTile - 1) / kTile;
  tile_marked_.assign(static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>(tiles_y_), 0);
  tiles_.reserve(tile_marked_.size());
  double sum2 = 0;
  for (std::size_t i = 0; i < gauss_.size(); ++i) {
    const double g = inverse_normal_cdf((static_cast<double>(i) + 0.5) / static_cast<double>(gauss_.size()));
    gauss_[i] = static_cast<float>(g);
    sum2 += g * g;
  }
  // The binned table has a slightly short tail; rescale to unit variance.
  const auto norm = static_cast<float>(1.0 / std::sqrt(sum2 / static_cast<double>(gauss_.size())));
  for (auto& g : gauss_) g *= norm;
  build_background(rim, inside_level);
}

double FrameRenderer::rim_coverage(double x, double y) const {
  const double xr = rim_cos_ * x + rim_sin_ * y;
  const double yr = -rim_sin_ * x + rim_cos_ * y;
  const double ia = 4.0 / (rim_.major * rim_.major);  // 1 / semi-axis^2
  const double ib = 4.0 / (rim_.minor * rim_.minor);
  const double f2 = xr * xr * ia + yr * yr * ib;
  // Far from the edge the coverage is exactly 0 or 1; skip the erfc there.
  if (f2 < rim_inner2_) return 1.0;
  if (f2 > rim_outer2_) return 0.0;
  const double f = std::sqrt(f2);
  // First-order signed distance to the ellipse: (f - 1) / |grad f|.
  const double d = (f - 1.0) * f / std::hypot(xr * ia, yr * ib);
  return edge_coverage(d, settings_.edge_blur);
}

void FrameRenderer::build_background(const Ellipse& rim, double inside_level) {
  const double cx = truth_.center.x();
  const double cy = truth_.center.y();
  const double lens = settings_.lens_radius;
  const double margin = kCutoff * std::max(settings_.edge_blur, 0.5);
  const double lens_in2 = std::pow(std::max(lens - margin, 0.0), 2);
  const double lens_out2 = std::pow(lens + margin, 2);
  const auto& light = settings_.conditions.ambient_light;
  const double rise = light.gradient_angle_deg * std::numbers::pi / 180;
  const double half_span = std::max(rim.major, 1.0);
  for (int v = 0; v < height_; ++v) {
    float* row = background_.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(width_);
    for (int u = 0; u < width_; ++u) {
      const double xl = u - cx;  // the lens reflection sits on the mirror axis
      const double yl = v - cy;
      const double r2 = xl * xl + yl * yl;
      // Daylight: a linear rise across the mirror's diameter.
      const double along = std::clamp((std::cos(rise) * xl + std::sin(rise) * yl) / half_span, -1.0, 1.0);
      double inside = inside_level + light.gradient * 0.5 * (1 + along);
      if (lens > 0 && r2 < lens_out2) {
        const double cover = r2 < lens_in2 ? 1.0 : edge_coverage(std::sqrt(r2) - lens, settings_.edge_blur);
        inside += cover * (settings_.lens_level - inside_level);
      }
      const double rim_cover = rim_coverage(u - rim.center.x(), v - rim.center.y());
      const double value = settings_.outside_level + rim_cover * (inside - settings_.outside_level);
      row[u] = static_cast<float>(value * scale_);
    }
  }
}

double FrameRenderer::sigma_at(double r) const {
  if (settings_.defocus_rate <= 0.0) return settings_.line_sigma;
  return std::hypot(settings_.line_sigma, settings_.defocus_rate * (r - settings_.focus_radius));
}

double FrameRenderer::line_value(const LaserProfile& profile, double u, double v) const {
  const double x = u - truth_.center.x();
  const double y = v - truth_.center.y();
  const double r = std::hypot(x, y);
  if (r < 1.0) return 0.0;
  const auto& pieces = profile.pieces();
  if (pieces.empty()) return 0.0;
  const double two_pi = 2.0 * std::numbers::pi;
  double psi_base = std::atan2(y, x) - profile.fan_start();
  psi_base -= two_pi * std::floor(psi_base / two_pi);
  const double width = profile.fan_width();
  const double phi = std::atan2(y, x);
  const double ghost_level = settings_.conditions.reflections.ghost_level;
  // Ends fade over the blur: reach a few sigmas of arc beyond them.
  const double sigma_max = sigma_at(r) + settings_.defocus_rate * kCutoff * settings_.line_sigma;
  const double reach = kCutoff * sigma_max / r;
  double value = 0.0;
  for (const double psi : {psi_base - two_pi, psi_base, psi_base + two_pi}) {
    if (psi < -reach || psi > width + reach) continue;
    for (std::size_t k = first_piece_reaching(pieces, psi - reach); k < pieces.size(); ++k) {
      const LinePiece& p = pieces[k];
      if (p.psi0 > psi + reach) break;
      double r_line = 0.0;
      if (psi < p.psi0) {
        if (!p.free0) continue;
        r_line = p.r0;
      } else if (psi > p.psi1) {
        if (!p.free1) continue;
        r_line = p.r1;
      } else {
        const auto exact = profile.radius_on(p, psi);
        if (!exact) continue;
        r_line = *exact;
      }
      const double sigma = sigma_at(r_line);
      const double dr = r - r_line;
      const double ghost = ghost_level > 0 ? ghost_level * effects_.ghost_weight(phi) : 0.0;
      const double dg = dr - settings_.conditions.reflections.ghost_offset;
      const bool near_line = std::abs(dr) <= kCutoff * sigma;
      if (!near_line && (ghost <= 0 || std::abs(dg) > kCutoff * sigma)) continue;
      double along = 1.0;  // fading at free ends, over the arc length at this pixel's radius
      if (p.free0) along *= normal_cdf((psi - p.psi0) * r / sigma);
      if (p.free1) along *= normal_cdf((p.psi1 - psi) * r / sigma);
      const double grain = effects_.line_factor(psi, psi * r_line);
      const double level = settings_.line_peak * (settings_.line_sigma / sigma) * along;
      if (near_line) value += level * grain * std::exp(-dr * dr / (2 * sigma * sigma));
      // The reflection keeps its own surface's reflectivity: it can outshine a dark stretch.
      if (ghost > 0) value += level * ghost * std::exp(-dg * dg / (2 * sigma * sigma));
    }
  }
  return value;
}

void FrameRenderer::mark_square(double u, double v, double half) {
  const int t0x = std::max(0, static_cast<int>(std::floor((u - half) / kTile)));
  const int t1x = std::min(tiles_x_ - 1, static_cast<int>(std::floor((u + half) / kTile)));
  const int t0y = std::max(0, static_cast<int>(std::floor((v - half) / kTile)));
  const int t1y = std::min(tiles_y_ - 1, static_cast<int>(std::floor((v + half) / kTile)));
  for (int ty = t0y; ty <= t1y; ++ty) {
    for (int tx = t0x; tx <= t1x; ++tx) {
      const int t = ty * tiles_x_ + tx;
      if (tile_marked_[static_cast<std::size_t>(t)] == 0) {
        tile_marked_[static_cast<std::size_t>(t)] = 1;
        tiles_.push_back(t);
      }
    }
  }
}

void FrameRenderer::mark_tiles(const LaserProfile& profile) {
  const auto& samples = profile.samples();
  const double cx = truth_.center.x();
  const double cy = truth_.center.y();
  const double rim_outer =
      0.5 * std::max(rim_.major, rim_.minor) + kCutoff * std::max(settings_.edge_blur, 0.5);
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const LineSample& s = samples[j];
    if (s.label < 0 || s.radius > rim_outer + kCutoff * sigma_at(s.radius)) continue;
    const double phi = profile.fan_start() + s.psi;
    const double half = kCutoff * sigma_at(s.radius) + 2.0 + settings_.conditions.motion_blur;
    const double u = cx + s.radius * std::cos(phi);
    const double v = cy + s.radius * std::sin(phi);
    mark_square(u, v, half);
    if (effects_.has_ghost() && effects_.ghost_weight(phi) > 0) {
      const double rg = s.radius + settings_.conditions.reflections.ghost_offset;
      mark_square(cx + rg * std::cos(phi), cy + rg * std::sin(phi), half);
    }
    if (j + 1 < samples.size() && samples[j + 1].label == s.label) {
      // Steep stretches (grazing incidence) move far radially between samples: fill the gap.
      const LineSample& n = samples[j + 1];
      const double phi_n = profile.fan_start() + n.psi;
      const double un = cx + n.radius * std::cos(phi_n);
      const double vn = cy + n.radius * std::sin(phi_n);
      const double gap = std::hypot(un - u, vn - v);
      const int steps = static_cast<int>(std::ceil(gap / half));
      for (int k = 1; k < steps; ++k) {
        const double f = static_cast<double>(k) / steps;
        const double psi = s.psi + f * (n.psi - s.psi);
        const double rr = s.radius + f * (n.radius - s.radius);
        mark_square(cx + rr * std::cos(profile.fan_start() + psi),
                    cy + rr * std::sin(profile.fan_start() + psi), half);
      }
    }
  }
}

void FrameRenderer::render(const LaserProfile* profile, std::uint64_t noise_seed, double drive_x,
                           std::uint8_t* data, std::ptrdiff_t stride) {
  const auto w = static_cast<std::size_t>(width_);
  effects_.set_frame(drive_x, noise_seed);
  if (profile != nullptr) {
    mark_tiles(*profile);
    for (const int t : tiles_) {
      const int u0 = (t % tiles_x_) * kTile;
      const int v0 = (t / tiles_x_) * kTile;
      for (int v = v0; v < std::min(v0 + kTile, height_); ++v) {
        for (int u = u0; u < std::min(u0 + kTile, width_); ++u) {
          const double value = blurred_line_value(*profile, u, v);
          if (value <= 0.0) continue;
          double cover = rim_coverage(u - rim_.center.x(), v - rim_.center.y()) * photometry_.line;
          if (photometry_.sectors != nullptr) {
            cover *=
                sector_factor(*photometry_.sectors, std::atan2(v - truth_.center.y(), u - truth_.center.x()));
          }
          line_[static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u)] =
              static_cast<float>(value * scale_ * cover);
        }
      }
    }
  }

  draw_lamps(drive_x);
  if (profile != nullptr) draw_glints(*profile, noise_seed);

  SplitMix rng{noise_seed};
  const auto noise = static_cast<float>(settings_.read_noise * scale_) * photometry_.noise;
  const float lit = photometry_.background;
  const auto top = static_cast<float>(max_value_);
  const bool mono8 = settings_.bit_depth == 8;
  for (int v = 0; v < height_; ++v) {
    const float* bg = background_.data() + static_cast<std::size_t>(v) * w;
    const float* ln = line_.data() + static_cast<std::size_t>(v) * w;
    std::uint8_t* row = data + static_cast<std::ptrdiff_t>(v) * stride;
    std::uint64_t bits = 0;
    for (std::size_t u = 0; u < w; ++u) {
      float value = bg[u] * lit + ln[u];
      if (noise > 0.0f) {
        if ((u & 3U) == 0) bits = rng.next();
        value += noise * gauss_[(bits >> (16 * (u & 3U))) & 0xFFFFU];
      }
      value = std::clamp(std::floor(value + 0.5f), 0.0f, top);
      if (mono8) {
        row[u] = static_cast<std::uint8_t>(value);
      } else {
        const auto q = static_cast<std::uint16_t>(value);
        std::memcpy(row + 2 * u, &q, 2);
      }
    }
  }

  apply_defects(data, stride);

  for (const int t : tiles_) {
    const int u0 = (t % tiles_x_) * kTile;
    const int v0 = (t / tiles_x_) * kTile;
    const int u1 = std::min(u0 + kTile, width_);
    for (int v = v0; v < std::min(v0 + kTile, height_); ++v) {
      std::fill_n(line_.data() + static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u0), u1 - u0,
                  0.0f);
    }
    tile_marked_[static_cast<std::size_t>(t)] = 0;
  }
  tiles_.clear();
}

}  // namespace omniprof::sim
