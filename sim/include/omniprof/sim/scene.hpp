// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The 3-D world of the virtual sensor: a few analytic surfaces (rectangles, boxes,
// cylinders) with exact ray intersection and exact point-to-surface distance.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace omniprof {

enum class SurfaceKind : std::uint8_t {
  Rectangle,  ///< a flat patch in the local xy-plane, normal local z; size = (half_x, half_y, -)
  Box,        ///< a solid box centred on the local origin; size = half extents
  Cylinder,   ///< an open tube around the local z-axis; size = (radius, half_length, -)
};

struct Surface {
  SurfaceKind kind = SurfaceKind::Rectangle;
  std::string name;                                        ///< "floor", "box 1", ...
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< local -> world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

/// A half-line: `origin + t * direction`, t >= 0, `direction` of unit length.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

/// Where a ray first meets the scene. `face` tells the part of the surface
/// (box: 0..5 for -x,+x,-y,+y,-z,+z; cylinder: 0 outside wall, 1 inside wall).
struct SurfaceHit {
  double t = 0;
  int surface = -1;
  int face = 0;
};

class Scene {
 public:
  Scene() = default;
  explicit Scene(std::vector<Surface> surfaces);

  const std::vector<Surface>& surfaces() const { return surfaces_; }
  void add(Surface surface);

  /// The nearest hit with t in (0, t_max), if any.
  std::optional<SurfaceHit> intersect(const Ray& ray,
                                      double t_max = std::numeric_limits<double>::infinity()) const;
  /// True when something lies strictly between `from` and `to` (a line of sight).
  bool blocked(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  /// The ray's distance to the unbounded continuation of one face (its plane or its
  /// cylinder wall); nullopt when the ray misses it. Used to evaluate a surface known
  /// to be hit at nearby angles without re-testing its bounds.
  std::optional<double> intersect_face(const Ray& ray, int surface, int face) const;
  /// Unsigned distance from a point to the nearest surface (metres); +inf for an empty scene.
  double distance(const Eigen::Vector3d& point) const;

 private:
  std::vector<Surface> surfaces_;
};

/// Distance from a point to one bounded surface.
double surface_distance(const Surface& surface, const Eigen::Vector3d& point);

}  // namespace omniprof
