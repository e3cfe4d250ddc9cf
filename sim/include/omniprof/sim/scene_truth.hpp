// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The ground truth of a simulated dataset (`truth.json`, docs/simulation.md):
// scene surfaces, true sensor, per-frame poses and line end points, mirror rim.
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "omniprof/core/sensor_config.hpp"
#include "omniprof/sim/scene.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

namespace omniprof {

struct FrameTruth {
  std::uint64_t index = 0;
  std::int64_t timestamp_ns = 0;
  std::size_t scene = 0;                                          ///< into SceneTruth::scenes()
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();    ///< T_world_base
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();  ///< T_world_sensor
  std::vector<LineSegment> segments;                              ///< static scenes only
  int rays_in_fan = 0;                                            ///< of the sensor's N rays
  int rays_visible = 0;  ///< in-fan rays with a laser point the camera sees
};

class SceneTruth {
 public:
  /// Throws IoError (unreadable) or FormatError (malformed, naming the file).
  static SceneTruth load(const std::filesystem::path& path);
  static SceneTruth parse(const std::string& text, const std::string& source);

  const std::string& scene_type() const { return type_; }
  const SensorConfig& sensor() const { return sensor_; }  ///< the true sensor
  const SensorConfig& nominal_sensor() const { return nominal_; }
  const std::vector<Scene>& scenes() const { return scenes_; }
  const std::vector<FrameTruth>& frames() const { return frames_; }
  const std::optional<Ellipse>& mirror() const { return mirror_; }

  /// Distance (metres) from a world point to the nearest surface of the first scene:
  /// the scene of every frame when it does not move (corridor, pipe, mirror).
  double distance(const Eigen::Vector3d& world) const;
  /// Distance to the scene of frame `index` (board and strips change between frames).
  double distance(const Eigen::Vector3d& world, std::size_t index) const;

 private:
  friend struct SceneTruthReader;  // sim/src/scene_truth.cpp fills the members

  std::string type_;
  SensorConfig sensor_;
  SensorConfig nominal_;
  std::vector<Scene> scenes_;
  std::vector<FrameTruth> frames_;
  std::optional<Ellipse> mirror_;
};

}  // namespace omniprof
