// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/design.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

void check_spec(const DesignSpec& s) {
  const auto positive = [](double v, const char* key) {
    if (!std::isfinite(v) || v <= 0) throw ConfigError(key, "must be a positive number");
  };
  positive(s.max_range, "max-range");
  positive(s.max_error, "max-error");
  positive(s.pixel_size, "pixel-size");
  positive(s.magnification, "magnification");
  if (s.width <= 0) throw ConfigError("width", "must be a positive number of pixels");
  if (s.height <= 0) throw ConfigError("height", "must be a positive number of pixels");
  if (s.rays <= 0) throw ConfigError("rays", "must be positive");
  if (!(s.fan_deg > 0 && s.fan_deg <= 360)) throw ConfigError("fan", "must be in (0, 360] degrees");
  if (s.frame_rate) positive(*s.frame_rate, "frame-rate");
  if (s.depth_of_field) positive(*s.depth_of_field, "depth-of-field");
}

SensorModel trial_model(const DesignSpec& s, double a, double b) {
  return SensorModel(sensor_config_for(s, a, b));
}

// Readable in messages whatever the magnitude (std::to_string prints 1e300 with 300 digits).
std::string with_unit(double value, const char* unit) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g %s", value, unit);
  return text;
}
std::string millimetres(double metres) { return with_unit(metres * 1e3, "mm"); }
std::string metres(double value) { return with_unit(value, "m"); }

struct MirrorShape {
  double a = 0;  ///< curvature, 1/m; 0: no mirror reaches the error
  double b = 0;  ///< baseline, m
};

// Eqs. 15 and 14 for a mirror h across seen through pixels of diagonal `diag`, error e at range d.
MirrorShape mirror_shape(double h, double diag, double d, double e) {
  const double numerator = h * e - diag * d;
  if (numerator <= 0) return {};
  const double a = std::sqrt(numerator / (h * (h + diag) * (h * e + diag * (d + e))));
  return {a, (2.0 * (1.0 - a * a * h * h) * d - h) / (4.0 * a * h)};
}

// The largest error below `e` that leaves a positive baseline: b falls from +inf (at the
// smallest reachable error) as the error grows; bisected on a log scale, since e may be 1e300.
double largest_error_with_baseline(double h, double diag, double d, double e) {
  double lo = diag * d / h;
  double hi = e;
  for (int i = 0; i < 200 && hi > lo * (1 + 1e-12); ++i) {
    const double mid = std::sqrt(lo) * std::sqrt(hi);
    (mirror_shape(h, diag, d, mid).b > 0 ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

SensorConfig sensor_config_for(const DesignSpec& s, double a, double b) {
  SensorConfig c;
  c.camera = {s.width, s.height, s.pixel_size};
  c.magnification = s.magnification;
  c.focal_length = 1.0 / (4.0 * a);
  c.baseline = b;
  c.center = {(s.width - 1) / 2.0, (s.height - 1) / 2.0};
  c.extraction.r_min = 0;
  c.extraction.r_max = std::min(s.width, s.height) / 2.0;
  c.extraction.rays = s.rays;
  return c;
}

Design compute_design(const DesignSpec& s) {
  check_spec(s);
  const double p = s.pixel_size / s.magnification;   // effective pixel p'
  const double h = std::min(s.width, s.height) * p;  // mirror diameter seen by the camera
  const double d = s.max_range;
  const double e = s.max_error;
  const double diag = p * std::numbers::sqrt2;

  const MirrorShape shape = mirror_shape(h, diag, d, e);
  if (shape.a == 0) {
    throw ConfigError("max-error",
                      "no mirror reaches " + millimetres(e) + " at " + metres(d) +
                          " with this camera and lens: relax --max-error above " + millimetres(diag * d / h) +
                          ", shorten --max-range, or use a camera with more pixels (the limit is "
                          "sqrt(2) d_MAX / min(W, H), whatever the lens)");
  }
  if (!(shape.b > 0)) {
    // The baseline shrinks as the error allowed grows: the mirror this error lets through is
    // so curved that the laser would sit behind it.
    throw ConfigError("max-error", "the baseline comes out <= 0: " + millimetres(e) + " at " + metres(d) +
                                       " is looser than any mirror of this camera needs; give --max-error "
                                       "at most " +
                                       millimetres(largest_error_with_baseline(h, diag, d, e)));
  }
  const double a = shape.a;
  const double b = shape.b;

  Design out;
  out.curvature = a;
  out.focal_length = 1.0 / (4.0 * a);
  out.baseline = b;
  out.mirror_diameter = h;
  out.mirror_depth = a * (h / 2) * (h / 2);
  const SensorModel model = trial_model(s, a, b);
  const double r_max = model.radius_from_range(d);
  out.max_range_error = model.quantization_range_error(r_max);
  out.max_angle_error_deg = model.max_quantization_angle_error(r_max) * 180.0 / std::numbers::pi;
  out.samples_per_profile = static_cast<int>(std::floor(s.rays * s.fan_deg / 360.0 + 1e-9));
  if (s.frame_rate) {
    out.profiles_per_second = *s.frame_rate;
    out.samples_per_second = *s.frame_rate * out.samples_per_profile;
  }
  if (s.depth_of_field && out.mirror_depth > *s.depth_of_field) {
    out.warnings.push_back("the mirror is " + std::to_string(out.mirror_depth * 1e3) +
                           " mm deep, more than the lens depth of field (" +
                           std::to_string(*s.depth_of_field * 1e3) +
                           " mm): the rim or the centre will be out of focus (paper Section 3.1); "
                           "a higher magnification (a smaller mirror) gives a shallower one, as does a "
                           "smaller --max-error at the cost of a longer baseline");
  }
  return out;
}

std::optional<double> max_range_error_for(const DesignSpec& s, double a, double b) {
  if (!(a > 0) || !(b > 0)) return std::nullopt;
  const SensorModel model = trial_model(s, a, b);
  const double r = model.radius_from_range(s.max_range);
  const double rim = std::min(s.width, s.height) * model.effective_pixel() / 2.0;
  if (r > rim) return std::nullopt;  // the laser at d_MAX misses the mirror
  try {
    return model.quantization_range_error(r);
  } catch (const DomainError&) {
    return std::nullopt;
  }
}

}  // namespace omniprof
