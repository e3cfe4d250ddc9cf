// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/ellipse.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
  const Eigen::Vector2d n(std::cos(th) * g.x() - std::sin(th) * g.y(),
                          std::sin(th) * g.x() + std::cos(th) * g.y());
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector2d(n / len) : Eigen::Vector2d(1.0, 0.0);
}

}  // namespace omniprof
