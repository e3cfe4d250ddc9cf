// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/settings_validation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

// Grey levels of any bit depth up to 16.
constexpr double kMaxGrey = 65535;

void require(bool ok, const char* key, const std::string& message) {
  if (!ok) throw ConfigError(key, message);
}

void grey_level(double value, const char* key) {
  require(std::isfinite(value) && value >= 0 && value <= kMaxGrey, key,
          fmt::format("must be a grey level from 0 to {}, got {}", kMaxGrey, value));
}

void positive(double value, const char* key) {
  require(std::isfinite(value) && value > 0, key, fmt::format("must be a positive number, got {}", value));
}

}  // namespace

void validate(const MirrorFitSettings& s) {
  grey_level(s.threshold, "threshold");
  positive(s.max_rms_residual, "max_rms_residual");
  require(std::isfinite(s.min_axis_fraction) && s.min_axis_fraction >= 0 && s.min_axis_fraction <= 1,
          "min_axis_fraction", fmt::format("must be from 0 to 1, got {}", s.min_axis_fraction));
  require(s.border_margin >= 0, "border_margin",
          fmt::format("must not be negative, got {}", s.border_margin));
  positive(s.edge_window, "edge_window");
}

void validate(const EdgeSettings& s) {
  grey_level(s.threshold, "threshold");
  const PixelRect& r = s.roi;
  // All zero is the whole image; anything else must be a region.
  const bool whole_image = r.u0 == 0 && r.v0 == 0 && r.u1 == 0 && r.v1 == 0;
  require(whole_image || (r.u0 >= 0 && r.v0 >= 0 && r.u1 > r.u0 && r.v1 > r.v0), "roi",
          fmt::format("({}, {}, {}, {}) is not a region: give u0 v0 u1 v1 with 0 <= u0 < u1 and 0 <= v0 < v1 "
                      "(all zero: the whole image)",
                      r.u0, r.v0, r.u1, r.v1));
  require(s.dilation >= 0 && s.dilation <= 64, "dilation",
          fmt::format("must be from 0 to 64, got {}", s.dilation));
  positive(s.min_length, "min_length");
  positive(s.max_width, "max_width");
  positive(s.step, "step");
  positive(s.half_width, "half_width");
  require(std::isfinite(s.fan_margin_deg) && s.fan_margin_deg >= 0, "fan_margin_deg",
          fmt::format("must not be negative, got {}", s.fan_margin_deg));
  require(s.border_margin >= 0, "border_margin",
          fmt::format("must not be negative, got {}", s.border_margin));
}

void validate(const ParamEstimationSettings& s) {
  positive(s.loss_scale, "loss_scale");
  positive(s.outlier_sigma, "outlier_sigma");
  // Two parameters (four with the centre) need more segments than that to be estimated at all.
  require(s.min_segments >= 3, "min_segments", fmt::format("must be at least 3, got {}", s.min_segments));
  require(std::isfinite(s.min_range_ratio) && s.min_range_ratio >= 1, "min_range_ratio",
          fmt::format("must be at least 1, got {}", s.min_range_ratio));
  positive(s.max_relative_sigma, "max_relative_sigma");
  require(s.max_iterations >= 1, "max_iterations",
          fmt::format("must be at least 1, got {}", s.max_iterations));
}

void validate(const BoardMeasurementSettings& s) {
  positive(s.nominal, "nominal");
  require(std::isfinite(s.direction_tolerance) && s.direction_tolerance > 0 && s.direction_tolerance <= 180,
          "direction_tolerance",
          fmt::format("must be above 0 and at most 180 degrees, got {}", s.direction_tolerance));
}

}  // namespace omniprof
