// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/sensor_config.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "omniprof/core/errors.hpp"

namespace omniprof {

namespace {

// The file stores the mount as translation and unit quaternion: only a rigid motion
// survives the round trip.
void validate_mount(const Eigen::Isometry3d& mount) {
  if (!mount.translation().allFinite()) throw ConfigError("mount.translation", "must be finite");
  const Eigen::Matrix3d r = mount.linear();
  if (!r.allFinite()) throw ConfigError("mount.rotation", "must be finite");
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || r.determinant() < 0) {
    throw ConfigError("mount.rotation", "must be a rotation (orthonormal, no scale, shear or reflection)");
  }
}

}  // namespace

void validate(const SensorConfig& c) {
  const auto positive = [](double value, const char* key) {
    if (!std::isfinite(value) || value <= 0) throw ConfigError(key, "must be a positive number");
  };
  if (c.format != kSensorFormat) {
    throw ConfigError("format", "'" + c.format + "' is not supported; this version reads " + kSensorFormat);
  }
  if (c.camera.width <= 0 || c.camera.width > kMaxImageSide) {
    throw ConfigError("camera.width", "must be an integer between 1 and " + std::to_string(kMaxImageSide));
  }
  if (c.camera.height <= 0 || c.camera.height > kMaxImageSide) {
    throw ConfigError("camera.height", "must be an integer between 1 and " + std::to_string(kMaxImageSide));
  }
  positive(c.camera.pixel_size, "camera.pixel_size");
  if (c.camera.bit_depth != 0 && (c.camera.bit_depth < 8 || c.camera.bit_depth > 16)) {
    throw ConfigError("camera.bit_depth", "must be between 8 and 16");
  }
  positive(c.magnification, "lens.magnification");
  positive(c.focal_length, "mirror.focal_length");
  if (!std::isfinite(c.baseline) || c.baseline <= 0) {
    throw ConfigError("laser.baseline", "must be a positive number (metres)");
  }
  if (!c.center.allFinite() || c.center.x() < -0.5 || c.center.y() < -0.5 ||
      c.center.x() > c.camera.width - 0.5 || c.center.y() > c.camera.height - 0.5) {
    throw ConfigError("mirror.center", "lies outside the " + std::to_string(c.camera.width) + " x " +
                                           std::to_string(c.camera.height) + " image");
  }
  if (!std::isfinite(c.fan_start_deg) || !std::isfinite(c.fan_end_deg)) {
    throw ConfigError("laser.fan", "must be finite");
  }
  if (c.fan_end_deg < c.fan_start_deg) throw ConfigError("laser.fan", "end is before start");
  if (c.fan_end_deg - c.fan_start_deg > 360.0) throw ConfigError("laser.fan", "is wider than 360 degrees");
  if (c.extraction.rays < 1 || c.extraction.rays > 1 << 16) {
    throw ConfigError("extraction.rays", "must be between 1 and 65536");
  }
  if (!std::isfinite(c.extraction.threshold) || c.extraction.threshold < 0) {
    throw ConfigError("extraction.threshold", "must be a non-negative number");
  }
  if (!std::isfinite(c.extraction.r_min) || c.extraction.r_min < 0) {
    throw ConfigError("extraction.r_min", "must be >= 0 pixels");
  }
  if (!std::isfinite(c.extraction.r_max) || c.extraction.r_max <= c.extraction.r_min) {
    throw ConfigError("extraction.r_max", "must be greater than extraction.r_min");
  }
  validate_mount(c.mount);
}

SensorConfig default_sensor_config(int width, int height) {
  SensorConfig c;
  c.camera = {width, height, 7e-6};
  c.magnification = 0.75;
  c.focal_length = 1.0 / (4.0 * 48.22);  // paper Table 4: a = 48.22 1/m
  c.baseline = 0.7569;                   // paper Table 4: b = 756.9 mm
  c.center = {(width - 1) / 2.0, (height - 1) / 2.0};
  c.extraction.r_max = height / 2.0;
  c.extraction.r_min = std::min(c.extraction.r_min, height / 20.0);  // small test images
  validate(c);
  return c;
}

}  // namespace omniprof
