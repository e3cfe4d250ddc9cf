// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Mount calibration (docs/reconstruction.md): T_base_sensor, the lever arm and bore-sight
// of the sensor on its platform, from a drive with turns past planar structure. The
// surfaces seen before and after a turn agree only with the right mount: every point is
// held against the local plane of the points of profiles far from its own in time, and
// the six mount parameters that make them agree are solved for. What the drive cannot
// tell (the vertical lever arm when the base only turns about z) is held and reported.
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "omniprof/calibration/trajectory_refiner.hpp"

namespace omniprof {

struct MountCalibrationOptions {
  /// Patches are built only from profiles at least this many indices from the point's own:
  /// neighbouring profiles share the mount error and agree whatever it is (100: 0.5 m at
  /// the 5 mm frame spacing of the paper).
  int min_gap = 100;
  /// Every n-th point is held against a patch; all of them build the patches. Residuals of
  /// points a few millimetres apart on one profile tell little more than one of them.
  int query_stride = 4;
  double search_radius = 0.12;     ///< surface patch radius, metres
  double planarity = 0.003;        ///< a patch is flat when its smallest / middle eigenvalue is below this
  double max_distance = 0.1;       ///< first round: farther from the patch's plane, no correspondence, metres
  double point_sigma = 0.001;      ///< stated 1-sigma of a point-to-plane residual, metres
  double loss_scale = 2.0;         ///< Cauchy loss scale, in residual sigmas (robust, at least point_sigma)
  int max_rounds = 30;             ///< linearisations (a correspondence search each)
  double tolerance = 0.1;          ///< stop when a step moves the mount less than this many of its sigmas
  double lever = 1.0;              ///< metres: rotation and translation compare as rad * lever
  double degeneracy_ratio = 1e-7;  ///< eigenvalue / largest below this: held at the start
  int threads = 1;                 ///< threads of the surface fits
  /// When set and it becomes true, calibrate() ends with Interrupted (checked before each
  /// round's correspondence search).
  const std::atomic<bool>* stop = nullptr;
};

/// The parameters, in the base frame: the bore-sight correction (roll, pitch, yaw about
/// the base axes, through the sensor's origin) and the lever arm (x, y, z).
inline constexpr std::array<const char*, 6> kMountParameters = {"roll", "pitch", "yaw", "x", "y", "z"};

struct MountCalibration {
  Eigen::Isometry3d base_sensor = Eigen::Isometry3d::Identity();  ///< the estimate
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  /// Estimate against start: rotation vector (rad, base axes) and lever arm change (m),
  /// base_sensor = (R(correction.head<3>()) R_start, t_start + correction.tail<3>()).
  Eigen::Matrix<double, 6, 1> correction = Eigen::Matrix<double, 6, 1>::Zero();
  /// Of `correction` (rad, m); rows and columns of held parameters are zero.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  std::array<bool, 6> determined{};  ///< per kMountParameters: false = held at the start
  std::vector<std::string> held;     ///< names of the held parameters
  std::size_t residuals = 0;         ///< correspondences of the last round
  double rms_before = 0;             ///< point-to-plane RMS at the start, metres
  double rms_after = 0;              ///< the same at the estimate
  double residual_sigma = 0;         ///< robust sigma of the last round's residuals, metres
  int rounds = 0;
  double seconds = 0;

  double sigma(int parameter) const { return std::sqrt(covariance(parameter, parameter)); }
};

class MountCalibrator {
 public:
  /// Throws ConfigError naming a bad option.
  explicit MountCalibrator(MountCalibrationOptions options = {});

  /// `profiles` in time order, posed by odometry; `start` the current mount. Throws
  /// CalibrationError when the drive determines none of the parameters (no surface seen
  /// again from elsewhere: a straight drive) or the solve diverges.
  /// Throws Interrupted when options.stop is raised.
  MountCalibration calibrate(const std::vector<ScanProfile>& profiles, const Eigen::Isometry3d& start) const;

  const MountCalibrationOptions& options() const { return options_; }

 private:
  MountCalibrationOptions options_;
};

}  // namespace omniprof
