// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/sim/scene.hpp"

#include <algorithm>
#include <cmath>

namespace omniprof {
namespace {

// Hits closer than this are the ray's own starting surface (a line of sight leaving a lit point).
constexpr double kMinT = 1e-9;

struct LocalRay {
  Eigen::Vector3d o;
  Eigen::Vector3d d;
};

LocalRay to_local(const Surface& s, const Ray& ray) {
  const Eigen::Matrix3d rt = s.pose.linear().transpose();
  return {rt * (ray.origin - s.pose.translation()), rt * ray.direction};
}

// Both roots of |(o + t d)_xy|^2 = R^2, ascending, without cancellation.
bool cylinder_roots(const LocalRay& r, double radius, double& t1, double& t2) {
  const double a = r.d.x() * r.d.x() + r.d.y() * r.d.y();
  if (a < 1e-18) return false;  // parallel to the axis
  const double b = 2.0 * (r.o.x() * r.d.x() + r.o.y() * r.d.y());
  const double c = r.o.x() * r.o.x() + r.o.y() * r.o.y() - radius * radius;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return false;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) {
    t1 = t2 = 0.0;
    return true;
  }
  t1 = q / a;
  t2 = c / q;
  if (t1 > t2) std::swap(t1, t2);
  return true;
}

std::optional<SurfaceHit> hit_surface(const Surface& s, const Ray& ray, double t_max) {
  const LocalRay r = to_local(s, ray);
  switch (s.kind) {
    case SurfaceKind::Rectangle: {
      if (std::abs(r.d.z()) < 1e-15) return std::nullopt;
      const double t = -r.o.z() / r.d.z();
      if (!(t > kMinT && t < t_max)) return std::nullopt;
      const Eigen::Vector3d p = r.o + t * r.d;
      if (std::abs(p.x()) > s.size.x() || std::abs(p.y()) > s.size.y()) return std::nullopt;
      return SurfaceHit{t, -1, 0};
    }
    case SurfaceKind::Box: {
      double t_near = -std::numeric_limits<double>::infinity();
      double t_far = std::numeric_limits<double>::infinity();
      int face_near = 0;
      int face_far = 0;
      for (int i = 0; i < 3; ++i) {
        const double h = s.size[i];
        if (std::abs(r.d[i]) < 1e-15) {
          if (std::abs(r.o[i]) > h) return std::nullopt;
          continue;
        }
        double ta = (-h - r.o[i]) / r.d[i];
        double tb = (h - r.o[i]) / r.d[i];
        int fa = 2 * i;
        int fb = 2 * i + 1;
        if (ta > tb) {
          std::swap(ta, tb);
          std::swap(fa, fb);
        }
        if (ta > t_near) {
          t_near = ta;
          face_near = fa;
        }
        if (tb < t_far) {
          t_far = tb;
          face_far = fb;
        }
      }
      if (t_near > t_far) return std::nullopt;
      if (t_near > kMinT && t_near < t_max) return SurfaceHit{t_near, -1, face_near};
      if (t_near <= kMinT && t_far > kMinT && t_far < t_max) return SurfaceHit{t_far, -1, face_far};
      return std::nullopt;
    }
    case SurfaceKind::Cylinder: {
      double t[2];
      if (!cylinder_roots(r, s.size.x(), t[0], t[1])) return std::nullopt;
      for (int face = 0; face < 2; ++face) {
        if (t[face] > kMinT && t[face] < t_max && std::abs(r.o.z() + t[face] * r.d.z()) <= s.size.y()) {
          return SurfaceHit{t[face], -1, face};
        }
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace

Scene::Scene(std::vector<Surface> surfaces) : surfaces_(std::move(surfaces)) {}

void Scene::add(Surface surface) { surfaces_.push_back(std::move(surface)); }

std::optional<SurfaceHit> Scene::intersect(const Ray& ray, double t_max) const {
  std::optional<SurfaceHit> best;
  for (std::size_t i = 0; i < surfaces_.size(); ++i) {
    const auto hit = hit_surface(surfaces_[i], ray, best ? best->t : t_max);
    if (hit) {
      best = hit;
      best->surface = static_cast<int>(i);
    }
  }
  return best;
}

bool Scene::blocked(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const Eigen::Vector3d delta = to - from;
  const double length = delta.norm();
  if (!(length > 0.0)) return false;
  const Ray ray{from, delta / length};
  return intersect(ray, length * (1.0 - 1e-12)).has_value();
}

std::optional<double> Scene::intersect_face(const Ray& ray, int surface, int face) const {
  if (surface < 0 || surface >= static_cast<int>(surfaces_.size())) return std::nullopt;
  const Surface& s = surfaces_[surface];
  const LocalRay r = to_local(s, ray);
  double t = -1.0;
  switch (s.kind) {
    case SurfaceKind::Rectangle:
      if (std::abs(r.d.z()) < 1e-15) return std::nullopt;
      t = -r.o.z() / r.d.z();
      break;
    case SurfaceKind::Box: {
      const int axis = face / 2;
      const double plane = (face % 2 == 0 ? -1.0 : 1.0) * s.size[axis];
      if (std::abs(r.d[axis]) < 1e-15) return std::nullopt;
      t = (plane - r.o[axis]) / r.d[axis];
      break;
    }
    case SurfaceKind::Cylinder: {
      double t1 = 0;
      double t2 = 0;
      if (!cylinder_roots(r, s.size.x(), t1, t2)) return std::nullopt;
      t = face == 0 ? t1 : t2;
      break;
    }
  }
  if (!(t > 0.0) || !std::isfinite(t)) return std::nullopt;
  return t;
}

double surface_distance(const Surface& s, const Eigen::Vector3d& point) {
  const Eigen::Vector3d p = s.pose.inverse() * point;
  switch (s.kind) {
    case SurfaceKind::Rectangle: {
      const double dx = std::max(std::abs(p.x()) - s.size.x(), 0.0);
      const double dy = std::max(std::abs(p.y()) - s.size.y(), 0.0);
      return std::sqrt(dx * dx + dy * dy + p.z() * p.z());
    }
    case SurfaceKind::Box: {
      const Eigen::Vector3d q = p.cwiseAbs() - s.size;
      if ((q.array() > 0.0).any()) return q.cwiseMax(0.0).norm();
      return -q.maxCoeff();  // inside: the nearest face
    }
    case SurfaceKind::Cylinder: {
      const double radial = std::hypot(p.x(), p.y()) - s.size.x();
      const double axial = std::max(std::abs(p.z()) - s.size.y(), 0.0);
      return std::hypot(radial, axial);
    }
  }
  return std::numeric_limits<double>::infinity();
}

double Scene::distance(const Eigen::Vector3d& point) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : surfaces_) best = std::min(best, surface_distance(s, point));
  return best;
}

}  // namespace omniprof
