// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Radial laser-peak extraction (paper Section 3.4, docs/model.md): a frame is
// sectioned along the in-fan rays phi_i = 2 pi i / N from the mirror centre and each ray
// yields at most one subpixel peak. Algorithm and its error budget: docs/extraction.md.
#include <cstdint>
#include <string>
#include <vector>

#include "omniprof/core/frame.hpp"
#include "omniprof/core/profile.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

/// Which peak a ray reports when it holds more than one (like the vendor SDKs).
enum class PeakSelection : std::uint8_t {
  Strongest,  ///< the highest maximum (ties: the nearest)
  Nearest,    ///< the one closest to the mirror centre
  Farthest,   ///< the one farthest from the mirror centre
  /// The one continuing the neighbouring rays' line furthest (ties: the strongest): a
  /// secondary reflection or a glint loses even where it is brighter.
  Continuity,
};

struct ExtractorOptions {
  PeakSelection selection = PeakSelection::Strongest;
  int max_width = 32;          ///< pixels: cap on the centre-of-mass window
  double noise_sigma = 2.0;    ///< grey levels (image's own depth), drives Peak::sigma
  int min_separation = 3;      ///< below-threshold samples that split two peaks on one ray
  int background_samples = 6;  ///< samples each side of the window that set the local background
  bool keep_rejected = false;  ///< fill Profile::rejected with the candidates not chosen
};

/// Parses "strongest", "nearest", "farthest", "continuity"; throws ConfigError with key "selection".
PeakSelection parse_peak_selection(const std::string& name);
/// The name parse_peak_selection reads.
std::string peak_selection_name(PeakSelection selection);

class Extractor {
 public:
  /// Validates `sensor` and `options` (ConfigError) and precomputes the ray geometry.
  explicit Extractor(const SensorConfig& sensor, ExtractorOptions options = {});

  /// Thread-safe: const and without shared mutable state, so many threads may call it
  /// on one Extractor. Reuses `out.peaks`' capacity (no allocation in steady state).
  /// Throws ConfigError when the frame's size (or, when the sensor file states one, its
  /// bit depth) differs from the sensor's camera or the view is inconsistent.
  void extract(const FrameView& frame, const FrameInfo& info, Profile& out) const;
  Profile extract(const FrameView& frame, const FrameInfo& info = {}) const;

  const SensorConfig& sensor() const { return sensor_; }
  const ExtractorOptions& options() const { return options_; }
  /// Rays inside the fan, in increasing index order.
  const std::vector<std::int32_t>& fan_rays() const { return rays_; }
  /// Samples along a ray: radius r_min + k pixels for k in [0, samples()).
  int samples() const { return samples_; }

 private:
  struct RayGeometry {
    float cos_phi = 0;
    float sin_phi = 0;
    std::int32_t k_begin = 0;  ///< first sample whose bilinear support is inside the image
    std::int32_t k_end = 0;    ///< one past the last such sample (k_begin == k_end: none)
  };
  /// Cells [begin, end) of one band of the candidate scan's grid that it reads.
  struct CellRun {
    std::int32_t band = 0;
    std::int32_t begin = 0;
    std::int32_t end = 0;
  };
  template <typename Pixel>
  void extract_typed(const FrameView& frame, Profile& out) const;
  template <typename P>
  bool scan(const FrameView& frame) const;

  SensorConfig sensor_;
  ExtractorOptions options_;
  int rays_total_ = 0;
  int samples_ = 0;
  int bin_samples_ = 1;                // samples per bit of the per-ray candidate mask
  std::vector<std::int32_t> rays_;     // in-fan ray indices
  std::vector<RayGeometry> geometry_;  // parallel to rays_
  std::vector<std::int32_t> slot_;     // ray index -> position in rays_, or -1
  std::vector<CellRun> cell_runs_;     // the cells that can touch an in-fan sample
  int cells_x_ = 0;                    // cells a band of the scan grid
  int bands_ = 0;                      // bands of the scan grid
};

}  // namespace omniprof
