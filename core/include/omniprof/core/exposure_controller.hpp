// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Automatic exposure for the laser line (docs/capture.md, "Exposure control"): a measure
// of the line taken from each profile, and a proportional controller in the logarithm of
// exposure that turns it into the next setting. No device in here: profile in, setting out.
#include <cstdint>
#include <string>
#include <vector>

#include "omniprof/core/exposure.hpp"
#include "omniprof/core/profile.hpp"

namespace omniprof {

enum class ExposureMode : std::uint8_t {
  Off,       ///< the source's own fixed exposure
  Auto,      ///< closed loop on the line's brightness
  Multiple,  ///< a fixed cycle of exposures merged per ray (exposure_merge.hpp)
};

/// "off", "auto", "multiple"; ConfigError naming `key` for anything else.
ExposureMode parse_exposure_mode(const std::string& text, const std::string& key = "exposure");
const char* to_string(ExposureMode mode);

struct ExposureControlConfig {
  ExposureMode mode = ExposureMode::Off;
  double target = 0.85;         ///< wanted line level, fraction of full scale
  double percentile = 0.93;     ///< of the peaks' intensities that make the line level
  double saturated_max = 0.01;  ///< share of saturated peaks above which exposure goes down
  double min_us = 10;           ///< range of exposure (further capped by the source's limits)
  double max_us = 100000;
  double min_gain_db = 0;  ///< gain range; equal bounds keep the gain fixed
  double max_gain_db = 0;
  double loop_gain = 0.7;       ///< Vp of the log law, stable in (0, 2) (docs/capture.md)
  double deadband = 0.05;       ///< relative level error left alone (quantised cameras)
  double max_step = 8;          ///< largest factor between two settings
  double min_line_share = 0.3;  ///< share of reference rays with a peak below which the line is lost
  double search_factor = 1.5;   ///< exposure factor a frame while searching for a lost line
  int ray_begin = 0;            ///< reference region of rays [begin, end); end 0: all rays
  int ray_end = 0;
  std::vector<double> cycle_us;  ///< multiple: 2-5 exposures, shortest first (empty: from the range)
  int cycle_length = 3;          ///< multiple with an empty cycle_us: geometric over [min_us, max_us]
};

/// Throws ConfigError naming the key for a value out of range.
void validate(const ExposureControlConfig& config);

/// What one profile says about the line, over the reference region's in-fan rays.
struct LineMeasure {
  double level = 0;            ///< percentile of the peaks' intensities, fraction of full scale
  double saturated_share = 0;  ///< of the peaks
  double peak_share = 0;       ///< of the region's in-fan rays holding a peak
  int rays = 0;                ///< in-fan rays of the region
};

/// `full_scale`: the frame's maximum grey level (FrameView::max_value()). `scratch` holds
/// the intensities (reused across frames, no allocation in steady state).
LineMeasure measure_line(const Profile& profile, int full_scale, const ExposureControlConfig& config,
                         std::vector<float>& scratch);

class ExposureController {
 public:
  /// Validates `config`; the range it works in is the config's within the source's `limits`.
  ExposureController(const ExposureControlConfig& config, const ExposureLimits& limits,
                     ExposureSetting start);

  /// The next setting from the line measured on a frame taken with `taken`. The law is
  /// referenced to `taken` rather than to the last command, so frames still in flight at
  /// an older setting repeat the same command instead of winding it up.
  ExposureSetting update(const LineMeasure& line, const ExposureSetting& taken);

  ExposureSetting current() const { return current_; }
  bool searching() const { return searching_; }
  /// The working range (config within the source's limits).
  const ExposureLimits& range() const { return range_; }

 private:
  ExposureSetting setting_for(double brightness) const;
  ExposureSetting search_step();

  ExposureControlConfig config_;
  ExposureLimits range_;
  ExposureSetting current_;
  bool searching_ = false;
  bool search_up_ = true;
};

/// The exposures of a multiple cycle: config.cycle_us, or cycle_length geometric steps over the
/// range; each clamped to `limits`.
std::vector<double> exposure_cycle(const ExposureControlConfig& config, const ExposureLimits& limits);

}  // namespace omniprof
