// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Trajectory refinement (docs/reconstruction.md): the odometry of a drive corrected by
// registering each profile against the surfaces the neighbouring profiles build.
// A sliding window of knots (corrections of T_world_base, interpolated between
// knots) is solved by least squares: point-to-plane residuals under a robust loss plus the
// odometry increments as priors weighted by their uncertainty. Directions the
// window's geometry does not determine (the axis of a straight corridor) are left
// to the odometry and reported.
#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace omniprof {

/// One profile to register: its odometry pose and some of its points.
struct ScanProfile {
  std::int64_t timestamp_ns = 0;
  Eigen::Isometry3d world_base = Eigen::Isometry3d::Identity();  ///< odometry at the profile's time
  std::vector<Eigen::Vector3f> points;                           ///< sensor frame, metres
};

struct RefinerOptions {
  int window_frames = 80;     ///< profiles solved together
  int knot_spacing = 1;       ///< profiles between knots of the correction (1: a knot each)
  int neighbour_frames = 30;  ///< profiles on either side whose points build the surfaces
  int passes = 2;             ///< sweeps of the window over the drive
  int rounds = 2;             ///< correspondence searches per window and pass
  int max_iterations = 8;     ///< Levenberg-Marquardt iterations per round
  /// Surface patch radius around a point, metres. Patches much smaller than the drive's
  /// jitter wavelength let the registration bend the walls with the jitter.
  double search_radius = 0.16;
  double planarity = 0.01;     ///< a patch is flat when its smallest / middle eigenvalue is below this
  double max_distance = 0.03;  ///< farther from the patch's plane: no correspondence, metres
  double point_sigma = 0.001;  ///< 1-sigma of a point-to-plane residual, metres
  double loss_scale = 2.0;     ///< Cauchy loss scale, in point sigmas
  /// Stated odometry uncertainty: per-sample jitter of the base pose (1 sigma) ...
  double jitter_position = 0.005;    ///< metres
  double jitter_rotation_deg = 0.3;  ///< degrees
  /// ... and drift per metre travelled.
  double drift_position = 0.01;         ///< metres per metre
  double drift_rotation_deg = 0.5;      ///< degrees per metre
  double lever = 1.0;                   ///< metres: rotation and translation compare as rad * lever
  double degeneracy_ratio = 1e-3;       ///< eigenvalue / largest below this: left to odometry
  double knot_degeneracy_ratio = 1e-6;  ///< the same for each knot's own correction (not reported)
  /// A window's update is kept only if it lowers the point-to-plane sum of squares by
  /// more than this many noise variances per free parameter (0: always kept).
  double significance = 10.0;
  int threads = 1;  ///< threads of the surface fits
  /// The walls run straight along every straight stretch of the drive (a corridor, not a
  /// curving tunnel): the odometry's heading-rate bias, which bends each stretch into an arc
  /// that local registration cannot see, is estimated from them and removed first.
  bool straight_walls = false;
  /// When set and it becomes true, refine() ends with Interrupted (checked before each
  /// correspondence search, every few tens of milliseconds).
  const std::atomic<bool>* stop = nullptr;
};

/// The outcome of one window (last pass).
struct RefinerWindow {
  std::size_t first = 0;  ///< profile index
  std::size_t count = 0;
  int iterations = 0;
  std::size_t residuals = 0;  ///< point-to-plane correspondences of the last round
  double rms_before = 0;      ///< point-to-plane RMS at the window's first round, metres
  double rms_after = 0;       ///< the same correspondences after the solve
  std::vector<std::string>
      degenerate;  ///< directions left to odometry: roll, pitch, yaw, x, y, z (base frame)
};

/// The odometry's heading-rate bias taken out before registration (RefinerOptions::straight_walls).
struct HeadingBiasReport {
  bool applied =
      false;  ///< false: no straight leg with a wall, within 3 sigmas of none, or at the search's edge
  double deg_per_m = 0;        ///< the estimate, removed when applied
  double sigma_deg_per_m = 0;  ///< from the fit's curvature, a profile's points on a wall one observation
  int walls = 0;               ///< walls (a side of a straight leg) used
  std::size_t points = 0;      ///< wall points the lines were fitted to
  double rms_before = 0;       ///< those points about their walls' lines under the odometry, metres
  double rms_after = 0;        ///< the same with the bias removed
};

struct RefinerReport {
  std::optional<HeadingBiasReport> heading_bias;  ///< set with straight_walls
  std::vector<RefinerWindow> windows;
  std::size_t degenerate_windows = 0;
  int iterations = 0;
  double rms_before = 0;  ///< over every window's first pass
  double rms_after = 0;   ///< over every window's last pass
  double seconds = 0;
};

class TrajectoryRefiner {
 public:
  /// Throws ConfigError naming a bad option.
  TrajectoryRefiner(const Eigen::Isometry3d& base_sensor, RefinerOptions options = {});

  /// Refined T_world_base of each profile (same order); `profiles` sorted in time.
  /// Throws Interrupted when options.stop is raised.
  std::vector<Eigen::Isometry3d> refine(const std::vector<ScanProfile>& profiles,
                                        RefinerReport* report = nullptr) const;

  const Eigen::Isometry3d& base_sensor() const { return base_sensor_; }
  const RefinerOptions& options() const { return options_; }

 private:
  Eigen::Isometry3d base_sensor_;
  RefinerOptions options_;
};

}  // namespace omniprof
