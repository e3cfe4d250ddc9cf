// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/ellipse.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "omniprof/core/errors.hpp"

namespace omniprof {

EllipseFit fit_ellipse(std::span<const Eigen::Vector2d> points) {
  if (points.size() < 6) {
    throw CalibrationError("an ellipse fit needs at least 6 boundary points, got " +
                           std::to_string(points.size()));
  }
  // Centring first keeps the float coordinates OpenCV works in exact to ~1e-5 px.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  std::vector<cv::Point2f> pts;
  pts.reserve(points.size());
  for (const auto& p : points)
    pts.emplace_back(static_cast<float>(p.x() - mean.x()), static_cast<float>(p.y() - mean.y()));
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
