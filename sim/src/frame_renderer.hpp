// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Draws one camera frame: a static background (ambient mirror disk, lens
// self-reflection, dark beyond the rim), the laser line drawn per pixel from the
// pixel's own (r, phi), read noise, quantization and saturation.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "field_effects.hpp"
#include "laser_profile.hpp"
#include "omniprof/sim/simulation_config.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

namespace omniprof::sim {

/// Per-frame scaling of the levels by exposure and reflectivity (exposure_response.hpp).
struct Photometry {
  float line = 1;                             ///< on the laser line
  float background = 1;                       ///< on ambient, lens and rim levels
  float noise = 1;                            ///< on the read noise
  const ExposureResponse* sectors = nullptr;  ///< reflectivity by fan angle; null: none
};

class FrameRenderer {
 public:
  /// `rim`: the mirror rim ellipse (pixels); `inside_level`: brightness inside it (8-bit scale).
  /// `seed`: the simulation's (fixes the sensor defects).
  FrameRenderer(const SensorConfig& truth, const RenderSettings& settings, const Ellipse& rim,
                double inside_level, std::uint64_t seed);

  /// Renders into `data`; `profile` null draws no laser. `noise_seed` fixes the noise and
  /// the grain; `drive_x` (metres travelled) places the lamps and reflectivity stretches.
  void render(const LaserProfile* profile, std::uint64_t noise_seed, double drive_x, std::uint8_t* data,
              std::ptrdiff_t stride);

  /// Scaling for the frames rendered from now on.
  void set_photometry(const Photometry& photometry) { photometry_ = photometry; }

  /// Line sigma (pixels) at image radius r: defocus grows it away from the focus radius.
  double sigma_at(double r) const;
  /// Noise-free line intensity (8-bit scale, before rim masking) at pixel (u, v).
  double line_value(const LaserProfile& profile, double u, double v) const;
  /// The same, averaged along the arc over the motion blur.
  double blurred_line_value(const LaserProfile& profile, double u, double v) const;
  /// Weight 0..1 of the secondary reflection at image angle phi (radians).
  double ghost_weight(double phi) const { return effects_.ghost_weight(phi); }

 private:
  void build_background(const Ellipse& rim, double inside_level);
  void mark_tiles(const LaserProfile& profile);
  void mark_square(double u, double v, double half);
  double rim_coverage(double x, double y) const;
  // Field conditions drawn on top of the line (field_render.cpp).
  void draw_lamps(double drive_x);
  void draw_glints(const LaserProfile& profile, std::uint64_t seed);
  void add_patch(int u0, int v0, int u1, int v1, const auto& value);
  void apply_defects(std::uint8_t* data, std::ptrdiff_t stride) const;

  SensorConfig truth_;
  RenderSettings settings_;
  Photometry photometry_;
  Ellipse rim_;
  double rim_cos_ = 1;
  double rim_sin_ = 0;
  double rim_inner2_ = 0;  // squared normalised radius inside which the rim covers fully
  double rim_outer2_ = 0;
  int width_;
  int height_;
  double scale_;  // output grey levels per 8-bit level
  int max_value_;
  std::vector<float> background_;  // output grey levels
  std::vector<float> line_;        // output grey levels, zero outside touched tiles
  std::vector<std::uint8_t> tile_marked_;
  std::vector<int> tiles_;
  int tiles_x_;
  int tiles_y_;
  FieldEffects effects_;
  std::array<float, 65536> gauss_{};  // inverse normal CDF at the midpoints of 2^16 bins
};

/// Smooth 0..1 coverage across an edge at signed distance d (pixels, > 0 outside) blurred by sigma.
double edge_coverage(double d, double sigma);

}  // namespace omniprof::sim
