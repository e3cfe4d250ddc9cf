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

// Local z -> world x, local x -> world y (the second leg's walls).
Eigen::Matrix3d facing_x() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d::UnitY();
  r.col(1) = Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  return r;
}

// Floor and ceiling of one leg: a rectangle between two corners in x and y.
void add_leg_floor(Scene& scene, const std::string& leg, Eigen::Vector2d lo, Eigen::Vector2d hi, double h) {
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  const Eigen::Vector3d half(0.5 * (hi.x() - lo.x()), 0.5 * (hi.y() - lo.y()), 0);
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  scene.add(make(SurfaceKind::Rectangle, leg + " floor", {c.x(), c.y(), 0}, id, half));
  scene.add(make(SurfaceKind::Rectangle, leg + " ceiling", {c.x(), c.y(), h}, id, half));
}

// Floor-to-ceiling pillars on both walls of a leg, staggered by half a spacing.
void add_pillars(Scene& scene, const LCorridorSettings& l, bool along_x, double from, double to,
                 double wall_a, double wall_b) {
  if (l.pillar_spacing <= 0) return;
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  int n = 0;
  for (const double wall : {wall_a, wall_b}) {
    const double inward = wall > 0.5 * (wall_a + wall_b) ? -1.0 : 1.0;
    const double across = wall + inward * l.pillar_depth / 2;
    const double offset = wall == wall_a ? 0.0 : l.pillar_spacing / 2;
    for (double s = from + l.pillar_spacing / 2 + offset; s < to; s += l.pillar_spacing) {
      const Eigen::Vector3d centre =
          along_x ? Eigen::Vector3d(s, across, l.height / 2) : Eigen::Vector3d(across, s, l.height / 2);
      const Eigen::Vector3d half =
          along_x ? Eigen::Vector3d(l.pillar_width / 2, l.pillar_depth / 2, l.height / 2)
                  : Eigen::Vector3d(l.pillar_depth / 2, l.pillar_width / 2, l.height / 2);
      scene.add(make(SurfaceKind::Box, "pillar " + std::to_string(++n), centre, id, half));
    }
  }
}

}  // namespace

Scene lcorridor_scene(const SimulationConfig& c) {
  const LCorridorSettings& l = c.lcorridor;
  const double w2 = l.width / 2;
  const double h = l.height;
  const double corner = c.drive.start_x + l.first_leg;
  const double x0 = c.drive.start_x - 5.0;
  const double y1 = l.second_leg + 5.0;
  Scene scene;
  add_leg_floor(scene, "first leg", {x0, -w2}, {corner + w2, w2}, h);
  add_leg_floor(scene, "second leg", {corner - w2, w2}, {corner + w2, y1}, h);
  const auto wall_x = [&](const std::string& name, double y, double from, double to) {
    scene.add(make(SurfaceKind::Rectangle, name, {0.5 * (from + to), y, h / 2}, facing_y(),
                   {0.5 * (to - from), h / 2, 0}));
  };
  const auto wall_y = [&](const std::string& name, double x, double from, double to) {
    scene.add(make(SurfaceKind::Rectangle, name, {x, 0.5 * (from + to), h / 2}, facing_x(),
                   {0.5 * (to - from), h / 2, 0}));
  };
  wall_x("first leg outer wall", -w2, x0, corner + w2);
  wall_x("first leg inner wall", w2, x0, corner - w2);
  wall_y("second leg outer wall", corner + w2, -w2, y1);
  wall_y("second leg inner wall", corner - w2, w2, y1);
  add_pillars(scene, l, true, c.drive.start_x, corner - w2 - l.pillar_width, -w2, w2);
  add_pillars(scene, l, false, w2 + l.pillar_width, l.second_leg, corner + w2, corner - w2);
  return scene;
}

Eigen::Isometry3d lcorridor_pose(const SimulationConfig& c, double seconds) {
  const LCorridorSettings& l = c.lcorridor;
  const double s = c.drive.speed * seconds;  // arc length from the start
  const double straight = l.first_leg - l.turn_radius;
  const double arc = std::numbers::pi / 2 * l.turn_radius;
  const double corner = c.drive.start_x + l.first_leg;
  Eigen::Vector2d p;
  double yaw = 0;
  if (s <= straight) {
    p = {c.drive.start_x + s, 0};
  } else if (s <= straight + arc) {
    yaw = (s - straight) / l.turn_radius;
    p = Eigen::Vector2d(corner - l.turn_radius, l.turn_radius) +
        l.turn_radius * Eigen::Vector2d(std::sin(yaw), -std::cos(yaw));
  } else {
    yaw = std::numbers::pi / 2;
    p = {corner, l.turn_radius + (s - straight - arc)};
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  return pose;
}

Eigen::Isometry3d path_pose(const SimulationConfig& c, double seconds) {
  return c.scene == "lcorridor" ? lcorridor_pose(c, seconds) : drive_pose(c.drive, seconds);
}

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
