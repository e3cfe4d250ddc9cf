// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The parabolic-mirror triangulation model (paper Section 2.2, docs/model.md).
//
// Units: `r` is the image-plane radius expressed on the mirror, in metres
// (r = r_px * p / M); `rho` is the range in the laser plane, in metres.
#include <Eigen/Core>
#include <span>

#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

class SensorModel {
 public:
  explicit SensorModel(const SensorConfig& config);  ///< validates; throws ConfigError

  const SensorConfig& config() const { return config_; }
  double curvature() const { return a_; }
  double focal_length() const { return config_.focal_length; }
  double baseline() const { return config_.baseline; }
  /// Effective pixel size p' = p / M (metres on the mirror per pixel).
  double effective_pixel() const { return pixel_; }
  /// The singular radius r = 1 / (2a) = 2F (metres) where the range diverges.
  double singular_radius() const { return 1.0 / (2.0 * a_); }

  // --- metric (metres on the mirror) ---
  /// Eq. 6. Throws DomainError unless 0 <= r < 1 / (2a).
  double range_from_radius(double r) const;
  /// Eq. 5 in the cancellation-free form 2 F rho / (sqrt(rho^2 + (F+b)^2) + F + b).
  double radius_from_range(double rho) const;
  /// d rho / d r = (1 + 4ab) (1 + 4 a^2 r^2) / (1 - 4 a^2 r^2)^2.
  double range_derivative(double r) const;

  // --- pixels ---
  double range_from_pixel_radius(double r_px) const { return range_from_radius(r_px * pixel_); }
  double pixel_radius_from_range(double rho) const { return radius_from_range(rho) / pixel_; }
  /// sigma_rho = |d rho / d r| * sigma_r, both radii in pixels, result in metres.
  double range_sigma(double r_px, double sigma_r_px) const;

  /// Image pixel (u, v) to a sensor-frame point (rho cos phi, rho sin phi, -b).
  /// Throws DomainError outside the valid radius.
  Eigen::Vector3d pixel_to_point(const Eigen::Vector2d& uv) const;
  /// Projects any sensor-frame point through the focus onto the image (eq. 4 with
  /// the point's own height in place of -b). Throws DomainError for points on the axis
  /// above the focus.
  Eigen::Vector2d point_to_pixel(const Eigen::Vector3d& point) const;

  // --- batches over whole profiles; invalid entries become NaN, the count is returned ---
  std::size_t ranges_from_pixel_radii(std::span<const double> r_px, std::span<double> rho) const;
  std::size_t pixels_to_points(std::span<const Eigen::Vector2d> uv, std::span<Eigen::Vector3d> points) const;

  // --- predicted uncertainty (paper Section 2.3) ---
  /// Eq. 11: worst-case range error from pixel quantization at radius r (metres on the mirror).
  double quantization_range_error(double r) const;
  /// Eq. 12 then eq. 11: the same bound against the range rho.
  double quantization_range_error_at_range(double rho) const;
  /// Eq. 13: angular error (radians) for a point at (r, theta) quantized to a pixel corner.
  double quantization_angle_error(double r, double theta) const;
  /// Eq. 13 maximised over theta.
  double max_quantization_angle_error(double r) const;

  /// Angle of ray i of the configured N: 2 pi i / N (docs/model.md).
  double ray_angle(int i) const;
  /// True when phi (radians) lies inside the laser fan.
  bool in_fan(double phi) const;

 private:
  SensorConfig config_;
  double a_;
  double k_;      // 1 + 4ab
  double pixel_;  // p / M
};

}  // namespace omniprof
