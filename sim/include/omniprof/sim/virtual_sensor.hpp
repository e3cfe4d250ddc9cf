// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The virtual sensor: renders camera frames of a scene through the exact forward
// model (paper eq. 5 with the true sensor's F, b, M, pixel size, centre and fan)
// and knows the ground truth of every frame.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omniprof/core/ellipse.hpp"
#include "omniprof/core/frame.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/sim/scene.hpp"
#include "omniprof/sim/simulation_config.hpp"

namespace omniprof {

/// The true laser return along one ray of the sensor's N.
struct RayTruth {
  bool hit = false;   ///< the laser meets a visible surface on this in-fan ray
  double range = 0;   ///< rho, metres in the laser plane
  double radius = 0;  ///< image radius of the line centre, pixels (eq. 5)
  int surface = -1;   ///< index into the frame's scene
  /// Image radius of the secondary reflection on this ray (render.conditions.reflections),
  /// which is not the line; 0 where there is none.
  double ghost_radius = 0;
};

/// One end of a continuous piece of the laser line.
struct SegmentEnd {
  double phi = 0;                  ///< radians
  double range = 0;                ///< metres
  Eigen::Vector2d pixel{0, 0};     ///< (u, v) of the line centre
  Eigen::Vector3d world{0, 0, 0};  ///< world point
  bool free = false;               ///< the line stops here (it fades); false: joins the next piece
};

/// A piece of the laser line on one face of one surface, between two angles.
struct LineSegment {
  int surface = -1;
  int face = 0;
  SegmentEnd start;  ///< smaller phi
  SegmentEnd end;
  /// Euclidean distance between the end points (metres): for a board, its side.
  double length() const { return (end.world - start.world).norm(); }
};

class VirtualSensor {
 public:
  explicit VirtualSensor(SimulationConfig config);  ///< validates; throws ConfigError
  ~VirtualSensor();
  VirtualSensor(VirtualSensor&&) noexcept;
  VirtualSensor& operator=(VirtualSensor&&) noexcept;

  const SimulationConfig& config() const;
  /// The nominal sensor file of the dataset (sensor.json), threshold scaled to the bit depth.
  const SensorConfig& sensor() const;
  /// The sensor used for rendering.
  const SensorConfig& true_sensor() const;
  std::size_t frame_count() const;
  bool moving() const;  ///< corridor, lcorridor and pipe drive; the others are static
  int bit_depth() const;
  PixelFormat pixel_format() const;
  /// Bytes of one tightly packed frame.
  std::size_t frame_bytes() const;

  FrameInfo frame_info(std::size_t index) const;           ///< index and timestamps of frame `index`
  Eigen::Isometry3d base_pose(std::size_t index) const;    ///< true T_world_base
  Eigen::Isometry3d sensor_pose(std::size_t index) const;  ///< T_world_base * T_base_sensor
  /// The scene of a frame (the board moves between frames; the others are fixed).
  const Scene& scene(std::size_t index) const;
  std::size_t scene_count() const;
  std::size_t scene_index(std::size_t index) const;
  /// Odometry samples (T_world_base) spanning every frame, as odometry.csv holds
  /// them: the true drive with the scene's `odometry_error`; empty for static scenes.
  std::vector<PoseSample> odometry() const;
  /// The true T_world_base at each frame's time (truth_trajectory.csv); empty for static scenes.
  std::vector<PoseSample> true_trajectory() const;

  /// Exact truth on each of the sensor's N rays (docs/model.md).
  std::vector<RayTruth> ray_truth(std::size_t index) const;
  /// The continuous pieces of the line in frame `index`, with exact end points.
  std::vector<LineSegment> segments(std::size_t index) const;
  /// The mirror scene's rim ellipse.
  std::optional<Ellipse> mirror_ellipse() const;

  /// Renders frame `index` into `data` (sensor height rows of `stride` bytes each,
  /// `stride` >= frame width * bytes per pixel). Not thread safe: one instance a thread.
  FrameView render(std::size_t index, std::uint8_t* data, std::ptrdiff_t stride);

  /// Exposure and gain of the frames rendered from now on (config().exposure says how the
  /// levels follow them); clamped to exposure_limits(). Starts at the reference exposure, 0 dB.
  ExposureSetting set_exposure(const ExposureSetting& setting);
  ExposureSetting exposure() const;
  ExposureLimits exposure_limits() const;

  /// The ground truth document (docs/simulation.md, "truth.json").
  std::string truth_json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniprof
