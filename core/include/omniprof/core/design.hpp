// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Sensor design from specifications (paper Section 2.3, eqs. 11-15).
#include <optional>
#include <string>
#include <vector>

#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

struct DesignSpec {
  double max_range = 3.0;    ///< d_MAX, metres
  double max_error = 0.01;   ///< range error allowed at d_MAX, metres
  int width = 2320;          ///< pixels
  int height = 1728;         ///< pixels
  double pixel_size = 7e-6;  ///< metres
  double magnification = 0.75;
  int rays = 2048;                       ///< radial directions per frame
  double fan_deg = 270.0;                ///< laser fan
  std::optional<double> frame_rate;      ///< frames per second
  std::optional<double> depth_of_field;  ///< lens depth of field, metres
};

struct Design {
  double curvature = 0;            ///< a, 1/m (eq. 15)
  double focal_length = 0;         ///< F = 1 / 4a, m
  double baseline = 0;             ///< b, m (eq. 14)
  double mirror_diameter = 0;      ///< D_M = min(W, H) p / M, m
  double mirror_depth = 0;         ///< sag at the rim a (D_M / 2)^2, m
  double max_range_error = 0;      ///< eq. 11 at d_MAX, m
  double max_angle_error_deg = 0;  ///< eq. 13 at d_MAX maximised over theta, degrees
  int samples_per_profile = 0;     ///< rays inside the fan
  std::optional<double> profiles_per_second;
  std::optional<double> samples_per_second;
  std::vector<std::string> warnings;
};

/// Throws ConfigError naming the specification to relax when there is no solution.
Design compute_design(const DesignSpec& spec);

/// A sensor file for trial (a, b) with the specification's camera, lens and rays, the
/// mirror centred in the image and the extraction radii spanning the whole mirror.
SensorConfig sensor_config_for(const DesignSpec& spec, double curvature, double baseline);

/// Eq. 11 at d_MAX for a trial (a, b); nullopt where the laser at d_MAX falls
/// outside the mirror (not visible), as in the paper's Figure 5.
std::optional<double> max_range_error_for(const DesignSpec& spec, double curvature, double baseline);

}  // namespace omniprof
