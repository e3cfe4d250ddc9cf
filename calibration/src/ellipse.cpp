#include "omniprof/calibration/ellipse.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

// Point relative to the centre, in the ellipse's own axes.
Eigen::Vector2d to_local(const Ellipse& e, const Eigen::Vector2d& p) {
  const double t = e.angle_deg * std::numbers::pi / 180.0;
  const Eigen::Vector2d d = p - e.center;
  return {std::cos(t) * d.x() + std::sin(t) * d.y(), -std::sin(t) * d.x() + std::cos(t) * d.y()};
}

}  // namespace

double Ellipse::eccentricity() const {
  if (!(major > 0.0)) return 0.0;
  const double q = minor / major;
  return std::sqrt(std::max(0.0, 1.0 - q * q));
}

Eigen::Vector2d Ellipse::point_at(double t) const {
  const double th = angle_deg * std::numbers::pi / 180.0;
  const double x = 0.5 * major * std::cos(t);
  const double y = 0.5 * minor * std::sin(t);
  return center + Eigen::Vector2d(std::cos(th) * x - std::sin(th) * y, std::sin(th) * x + std::cos(th) * y);
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> Ellipse::major_axis_ends() const {
  return {point_at(0.0), point_at(std::numbers::pi)};
}

double Ellipse::distance(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = to_local(*this, p);
  const double a2 = 0.25 * major * major;
  const double b2 = 0.25 * minor * minor;
  const double f = q.x() * q.x() / a2 + q.y() * q.y() / b2 - 1.0;
  const double g = 2.0 * std::hypot(q.x() / a2, q.y() / b2);
  return g > 0.0 ? f / g : -0.5 * minor;
}

Eigen::Vector2d Ellipse::normal(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = to_local(*this, p);
  const Eigen::Vector2d g(q.x() / (0.25 * major * major), q.y() / (0.25 * minor * minor));
  const double th = angle_deg * std::numbers::pi / 180.0;
  const Eigen::Vector2d n(std::cos(th) * g.x() - std::sin(th) * g.y(), std::sin(th) * g.x() + std::cos(th) * g.y());
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector2d(n / len) : Eigen::Vector2d(1.0, 0.0);
}

EllipseFit fit_ellipse(std::span<const Eigen::Vector2d> points) {
  if (points.size() < 6) {
    throw CalibrationError("an ellipse fit needs at least 6 boundary points, got " + std::to_string(points.size()));
  }
  // Centring first keeps the float coordinates OpenCV works in exact to ~1e-5 px.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  std::vector<cv::Point2f> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.emplace_back(static_cast<float>(p.x() - mean.x()), static_cast<float>(p.y() - mean.y()));
  const cv::RotatedRect box = cv::fitEllipseDirect(pts);
  if (!(box.size.width > 0.0f) || !(box.size.height > 0.0f) || !std::isfinite(box.center.x) ||
      !std::isfinite(box.center.y)) {
    throw CalibrationError("the boundary points do not determine an ellipse (collinear or degenerate)");
  }
  EllipseFit fit;
  Ellipse& e = fit.ellipse;
  e.center = mean + Eigen::Vector2d(box.center.x, box.center.y);
  double w = box.size.width;
  double h = box.size.height;
  double angle = box.angle;
  if (h > w) {
    std::swap(w, h);
    angle += 90.0;
  }
  e.major = w;
  e.minor = h;
  e.angle_deg = std::fmod(std::fmod(angle, 180.0) + 180.0, 180.0);
  double sum = 0;
  for (const auto& p : points) {
    const double d = e.distance(p);
    sum += d * d;
  }
  fit.rms_residual = std::sqrt(sum / static_cast<double>(points.size()));
  return fit;
}

}  // namespace omniprof
