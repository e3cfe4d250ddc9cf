// SPDX-License-Identifier: BSD-3-Clause
#include "scene_library.hpp"

#include <cmath>
#include <numbers>

namespace omniprof::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Surface make(SurfaceKind kind, std::string name, const Eigen::Vector3d& centre,
             const Eigen::Matrix3d& rotation, const Eigen::Vector3d& size) {
  Surface s;
  s.kind = kind;
  s.name = std::move(name);
  s.pose.linear() = rotation;
  s.pose.translation() = centre;
  s.size = size;
  return s;
}

// Local z -> world x (for long things along the corridor).
Eigen::Matrix3d along_x() {
  return Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
// Local z -> world y (wall normals), local x stays world x.
Eigen::Matrix3d facing_y() {
  return Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// The objects of the paper's Figure 14 sit in the middle of the driven stretch.
void add_wall_objects(Scene& scene, const SimulationConfig& c, double x0, double span) {
  const double w = c.corridor.width;
  const double h = c.corridor.height;
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  scene.add(make(SurfaceKind::Box, "box on the right wall", {x0 + 0.25 * span, -w / 2 + 0.05, 1.3}, id,
                 {0.05, 0.05, 0.05}));
  scene.add(make(SurfaceKind::Box, "box on the left wall", {x0 + 0.6 * span, w / 2 - 0.04, 0.6}, id,
                 {0.06, 0.04, 0.05}));
  scene.add(make(SurfaceKind::Cylinder, "pipe under the ceiling", {x0 + 0.6 * span, w / 2 - 0.09, h - 0.15},
                 along_x(), {0.05, 0.25 * span, 0}));
}

}  // namespace

Eigen::Isometry3d drive_mount(const DriveSettings& d) {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d::UnitY();
  r.col(1) = Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.linear() = r;
  mount.translation() = Eigen::Vector3d(d.sensor_forward, 0.0, d.sensor_height);
  return mount;
}

Eigen::Isometry3d drive_pose(const DriveSettings& d, double seconds) {
  const double x = d.start_x + d.speed * seconds;
  const double k = 2.0 * std::numbers::pi / d.wander_wavelength;
  const double y = d.wander_amplitude * std::sin(k * x);
  const double yaw = std::atan(d.wander_amplitude * k * std::cos(k * x));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, 0.0);
  return pose;
}

Scene corridor_scene(const SimulationConfig& c, double scan_x, double scan_length) {
  const double x_min = scan_x - 5.0;
  const double x_max = scan_x + scan_length + 5.0;
  const double w = c.corridor.width;
  const double h = c.corridor.height;
  const double len = x_max - x_min;
  const double xc = 0.5 * (x_min + x_max);
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  Scene scene;
  scene.add(make(SurfaceKind::Rectangle, "floor", {xc, 0, 0}, id, {len / 2, w / 2, 0}));
  scene.add(make(SurfaceKind::Rectangle, "ceiling", {xc, 0, h}, id, {len / 2, w / 2, 0}));
  scene.add(make(SurfaceKind::Rectangle, "left wall", {xc, w / 2, h / 2}, facing_y(), {len / 2, h / 2, 0}));
  scene.add(make(SurfaceKind::Rectangle, "right wall", {xc, -w / 2, h / 2}, facing_y(), {len / 2, h / 2, 0}));
  if (c.corridor.objects) add_wall_objects(scene, c, scan_x, scan_length);
  return scene;
}

Scene pipe_scene(const SimulationConfig& c, double scan_x, double scan_length) {
  const double x_min = scan_x - 5.0;
  const double x_max = scan_x + scan_length + 5.0;
  Scene scene;
  const Eigen::Vector3d centre(0.5 * (x_min + x_max), c.pipe.axis_offset.x(),
                               c.drive.sensor_height + c.pipe.axis_offset.y());
  scene.add(
      make(SurfaceKind::Cylinder, "pipe", centre, along_x(), {c.pipe.radius, 0.5 * (x_max - x_min), 0}));
  return scene;
}

Scene board_scene(const SimulationConfig& c, double distance, double alpha_deg) {
  const double alpha = alpha_deg * kDeg;
  const double normal_angle = alpha + c.board.tilt_deg * kDeg;
  const Eigen::Vector3d direction(std::cos(alpha), std::sin(alpha), 0);
  const Eigen::Vector3d normal(std::cos(normal_angle), std::sin(normal_angle), 0);
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d::UnitZ().cross(normal);  // along the laser line
  r.col(1) = Eigen::Vector3d::UnitZ();
  r.col(2) = normal;
  const Eigen::Vector3d origin(0, 0, -c.truth.baseline);
  const Eigen::Vector3d centre = origin + distance * direction + c.board.offset * Eigen::Vector3d::UnitZ();
  Scene scene;
  scene.add(make(SurfaceKind::Rectangle, "board", centre, r, {c.board.side / 2, c.board.side / 2, 0}));
  return scene;
}

Scene strips_scene(const SimulationConfig& c, double shift) {
  Scene scene;
  const Eigen::Vector3d origin(0, 0, -c.truth.baseline);
  int n = 0;
  for (const Lath& lath : c.strips.laths) {
    const double phi = lath.phi_deg * kDeg;
    const Eigen::Vector3d radial(std::cos(phi), std::sin(phi), 0);
    Eigen::Matrix3d r;
    r.col(0) = Eigen::Vector3d(std::sin(phi), -std::cos(phi), 0);  // across the lit face
    r.col(1) = radial;
    r.col(2) = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d centre = origin + (lath.distance + shift + c.strips.depth / 2) * radial;
    scene.add(make(SurfaceKind::Box, "lath " + std::to_string(++n), centre, r,
                   {c.strips.thickness / 2, c.strips.depth / 2, c.strips.length / 2}));
  }
  return scene;
}

}  // namespace omniprof::sim
