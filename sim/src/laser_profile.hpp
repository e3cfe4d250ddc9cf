// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The laser line of one frame as continuous pieces over the fan, found by casting
// the laser plane's rays into the scene and locating every change of surface to
// machine precision. Inside a piece the line radius is evaluated exactly at any
// angle, so the renderer can draw each pixel from its own (r, phi).
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "omniprof/core/sensor_model.hpp"
#include "omniprof/sim/scene.hpp"

namespace omniprof::sim {

/// Angles are psi = phi - fan_start (radians), so a piece never wraps.
struct LinePiece {
  double psi0 = 0;
  double psi1 = 0;
  int surface = -1;
  int face = 0;
  bool free0 = true;  ///< the line ends (fades) at psi0
  bool free1 = true;  ///< ... at psi1
  double r0 = 0;      ///< line radius at the ends, pixels
  double r1 = 0;
};

/// A sample of the fine angular grid (for finding pixels near the line).
struct LineSample {
  double psi = 0;
  double radius = 0;  ///< pixels; < 0: no line at this angle
  int label = -1;     ///< surface * 8 + face, -1 for none
};

class LaserProfile {
 public:
  /// `rim_radius` (pixels) sets the fine grid: half a pixel of arc at the rim.
  LaserProfile(const SensorModel& model, double rim_radius);

  /// Traces one frame. `world_sensor` is T_world_sensor.
  void trace(const Scene& scene, const Eigen::Isometry3d& world_sensor, bool occlusion);

  const std::vector<LinePiece>& pieces() const { return pieces_; }
  const std::vector<LineSample>& samples() const { return samples_; }
  double fan_start() const { return fan_start_; }
  double fan_width() const { return fan_width_; }

  /// Exact line radius (pixels) of a piece's face at angle psi (also outside the piece).
  std::optional<double> radius_on(const LinePiece& piece, double psi) const;
  /// Full cast at psi: the visible hit, if any.
  std::optional<SurfaceHit> cast(double psi) const;
  /// The world ray of the laser plane at angle psi.
  Ray ray(double psi) const;

 private:
  int label_at(double psi, double* radius) const;
  void close_piece(LinePiece& piece, double psi, bool free);

  const SensorModel& model_;
  double fan_start_;
  double fan_width_;
  std::size_t grid_;
  const Scene* scene_ = nullptr;
  Eigen::Isometry3d world_sensor_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d focus_world_ = Eigen::Vector3d::Zero();
  bool occlusion_ = true;
  std::vector<LinePiece> pieces_;
  std::vector<LineSample> samples_;
};

/// Index of the piece containing psi, or of the first piece after it (pieces.size() if none).
std::size_t first_piece_reaching(const std::vector<LinePiece>& pieces, double psi);

}  // namespace omniprof::sim
