// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/sensor_model.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "number_text.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/range_equation.hpp"

namespace omniprof {

SensorModel::SensorModel(const SensorConfig& config) : config_(config) {
  validate(config_);
  a_ = config_.curvature();
  k_ = 1.0 + 4.0 * a_ * config_.baseline;
  pixel_ = config_.camera.pixel_size / config_.magnification;
}

double SensorModel::range_from_radius(double r) const {
  if (!(r >= 0.0) || !(2.0 * a_ * r < 1.0)) {
    throw DomainError("radius " + number_text(r) + " m is outside the model's domain 0 <= r < " +
                      number_text(singular_radius()) + " m (2ar < 1)");
  }
  return omniprof::range_from_radius(r, a_, config_.baseline);
}

double SensorModel::radius_from_range(double rho) const {
  if (!(rho >= 0.0) || !std::isfinite(rho)) {
    throw DomainError("range " + number_text(rho) + " m must be finite and >= 0");
  }
  const double fb = config_.focal_length + config_.baseline;
  return 2.0 * config_.focal_length * rho / (std::hypot(rho, fb) + fb);
}

double SensorModel::range_derivative(double r) const {
  const double q = 4.0 * a_ * a_ * r * r;
  if (!(q < 1.0)) throw DomainError("radius " + number_text(r) + " m is at or past the singularity");
  return k_ * (1.0 + q) / ((1.0 - q) * (1.0 - q));
}

double SensorModel::range_sigma(double r_px, double sigma_r_px) const {
  return std::abs(range_derivative(r_px * pixel_)) * sigma_r_px * pixel_;
}

Eigen::Vector3d SensorModel::pixel_to_point(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xy = (uv - config_.center) * pixel_;
  const double rho = range_from_radius(xy.norm());
  const double phi = std::atan2(xy.y(), xy.x());
  return {rho * std::cos(phi), rho * std::sin(phi), -config_.baseline};
}

Eigen::Vector2d SensorModel::point_to_pixel(const Eigen::Vector3d& point) const {
  const double rho = std::hypot(point.x(), point.y());
  const double f = config_.focal_length;
  const double h = f - point.z();  // height of the focus above the point
  const double denom = std::hypot(rho, h) + h;
  if (!(denom > 0.0) || !point.allFinite()) {
    throw DomainError("point is on the mirror axis above the focus: it has no image");
  }
  const double r = 2.0 * f * rho / denom;
  const double scale = rho > 0.0 ? r / rho / pixel_ : 0.0;
  return config_.center + Eigen::Vector2d(point.x(), point.y()) * scale;
}

std::size_t SensorModel::ranges_from_pixel_radii(std::span<const double> r_px, std::span<double> rho) const {
  if (rho.size() < r_px.size()) throw ConfigError("", "output span is shorter than the input");
  std::size_t invalid = 0;
  const double a2 = 4.0 * a_ * a_;
  for (std::size_t i = 0; i < r_px.size(); ++i) {
    const double r = r_px[i] * pixel_;
    if (r >= 0.0 && a2 * r * r < 1.0) {
      rho[i] = omniprof::range_from_radius(r, a_, config_.baseline);
    } else {
      rho[i] = std::numeric_limits<double>::quiet_NaN();
      ++invalid;
    }
  }
  return invalid;
}

std::size_t SensorModel::pixels_to_points(std::span<const Eigen::Vector2d> uv,
                                          std::span<Eigen::Vector3d> points) const {
  if (points.size() < uv.size()) throw ConfigError("", "output span is shorter than the input");
  std::size_t invalid = 0;
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const Eigen::Vector2d xy = (uv[i] - config_.center) * pixel_;
    const double r_squared = xy.squaredNorm();
    if (4.0 * a_ * a_ * r_squared < 1.0 && xy.allFinite()) {
      const double s = range_over_radius(r_squared, a_, config_.baseline);
      points[i] = {xy.x() * s, xy.y() * s, -config_.baseline};
    } else {
      points[i].setConstant(std::numeric_limits<double>::quiet_NaN());
      ++invalid;
    }
  }
  return invalid;
}

double SensorModel::quantization_range_error(double r) const {
  const double d = pixel_ * std::numbers::sqrt2;  // p' sqrt(2): the pixel diagonal
  const double outer = 2.0 * r + d;
  const double denom = 1.0 - a_ * a_ * outer * outer;
  if (!(denom > 0.0)) throw DomainError("radius plus half a pixel diagonal reaches the singularity");
  return d / 2.0 * k_ / (1.0 - 4.0 * a_ * a_ * r * r) * (1.0 + 2.0 * a_ * a_ * outer * r) / denom;
}

double SensorModel::quantization_range_error_at_range(double rho) const {
  // Eq. 12 is the forward model; radius_from_range evaluates it without cancellation.
  return quantization_range_error(radius_from_range(rho));
}

double SensorModel::quantization_angle_error(double r, double theta) const {
  // Eq. 13 with the effective pixel p' (the radius is on the mirror): the sample seen
  // at the pixel's north-west corner.
  const double dtheta =
      std::atan2(2.0 * r * std::sin(theta) + pixel_, 2.0 * r * std::cos(theta) - pixel_) - theta;
  return std::remainder(dtheta, 2.0 * std::numbers::pi);
}

double SensorModel::max_quantization_angle_error(double r) const {
  // The corner offset is perpendicular to the ray at theta = 45 degrees (mod 90).
  return std::abs(quantization_angle_error(r, std::numbers::pi / 4.0));
}

double SensorModel::ray_angle(int i) const { return 2.0 * std::numbers::pi * i / config_.extraction.rays; }

bool SensorModel::in_fan(double phi) const {
  const double deg = phi * 180.0 / std::numbers::pi;
  // Compare modulo 360 against a fan that may start below 0 or end above 360.
  const double start = config_.fan_start_deg;
  const double offset = std::fmod(std::fmod(deg - start, 360.0) + 360.0, 360.0);
  const double width = config_.fan_end_deg - start;
  return offset <= width + 1e-9 || width >= 360.0;
}

}  // namespace omniprof
