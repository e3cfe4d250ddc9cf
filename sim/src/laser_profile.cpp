// SPDX-License-Identifier: BSD-3-Clause
#include "laser_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace omniprof::sim {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// Radii of two faces meeting at a boundary closer than this (pixels) form a continuous line (a corner).
constexpr double kJoinTolerance = 1e-6;
}  // namespace

LaserProfile::LaserProfile(const SensorModel& model, double rim_radius)
    : model_(model),
      fan_start_(model.config().fan_start_deg * kDeg),
      fan_width_((model.config().fan_end_deg - model.config().fan_start_deg) * kDeg) {
  const double step = 0.5 / std::max(rim_radius, 10.0);
  grid_ = static_cast<std::size_t>(std::ceil(fan_width_ / step)) + 1;
  samples_.reserve(grid_);
  pieces_.reserve(64);
}

Ray LaserProfile::ray(double psi) const {
  const double phi = fan_start_ + psi;
  const Eigen::Vector3d origin(0.0, 0.0, -model_.baseline());
  const Eigen::Vector3d dir(std::cos(phi), std::sin(phi), 0.0);
  return {world_sensor_ * origin, world_sensor_.linear() * dir};
}

std::optional<SurfaceHit> LaserProfile::cast(double psi) const {
  const Ray r = ray(psi);
  auto hit = scene_->intersect(r);
  if (hit && occlusion_ && scene_->blocked(r.origin + hit->t * r.direction, focus_world_))
    return std::nullopt;
  return hit;
}

std::optional<double> LaserProfile::radius_on(const LinePiece& piece, double psi) const {
  const auto t = scene_->intersect_face(ray(psi), piece.surface, piece.face);
  if (!t) return std::nullopt;
  return model_.pixel_radius_from_range(*t);
}

int LaserProfile::label_at(double psi, double* radius) const {
  const auto hit = cast(psi);
  if (!hit) return -1;
  if (radius != nullptr) *radius = model_.pixel_radius_from_range(hit->t);
  return hit->surface * 8 + hit->face;
}

void LaserProfile::close_piece(LinePiece& piece, double psi, bool free) {
  piece.psi1 = psi;
  piece.free1 = free;
  piece.r1 = radius_on(piece, psi).value_or(piece.r0);
  pieces_.push_back(piece);
}

void LaserProfile::trace(const Scene& scene, const Eigen::Isometry3d& world_sensor, bool occlusion) {
  scene_ = &scene;
  world_sensor_ = world_sensor;
  focus_world_ = world_sensor * Eigen::Vector3d(0.0, 0.0, model_.focal_length());
  occlusion_ = occlusion;
  pieces_.clear();
  samples_.clear();

  const double step = fan_width_ / static_cast<double>(grid_ - 1);
  LinePiece open;
  bool is_open = false;
  int previous = -1;
  double previous_psi = 0.0;
  for (std::size_t j = 0; j < grid_; ++j) {
    const double psi = j + 1 == grid_ ? fan_width_ : static_cast<double>(j) * step;
    double radius = -1.0;
    const int label = label_at(psi, &radius);
    samples_.push_back({psi, radius, label});
    if (j > 0 && label != previous) {
      // Bisect to the change of surface: lo keeps the old label, hi the new one.
      double lo = previous_psi;
      double hi = psi;
      for (int it = 0; it < 80 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (label_at(mid, nullptr) == previous) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      bool join = false;
      LinePiece next;
      if (label >= 0) {
        next.surface = label / 8;
        next.face = label % 8;
        next.psi0 = hi;
        next.r0 = radius_on(next, hi).value_or(radius);
      }
      if (is_open && label >= 0) {
        const auto r_old = radius_on(open, hi);
        join = r_old && std::abs(*r_old - next.r0) < kJoinTolerance;
      }
      if (is_open) close_piece(open, join ? hi : lo, !join);
      is_open = label >= 0;
      if (is_open) {
        next.free0 = !join;
        open = next;
      }
    } else if (j == 0 && label >= 0) {
      open.surface = label / 8;
      open.face = label % 8;
      open.psi0 = 0.0;
      open.free0 = true;
      open.r0 = radius;
      is_open = true;
    }
    previous = label;
    previous_psi = psi;
  }
  if (is_open) close_piece(open, fan_width_, true);
}

std::size_t first_piece_reaching(const std::vector<LinePiece>& pieces, double psi) {
  const auto it = std::lower_bound(pieces.begin(), pieces.end(), psi,
                                   [](const LinePiece& p, double value) { return p.psi1 < value; });
  return static_cast<std::size_t>(it - pieces.begin());
}

}  // namespace omniprof::sim
