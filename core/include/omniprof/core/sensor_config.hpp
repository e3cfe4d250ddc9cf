// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Every parameter of one instrument (the sensor file, docs/formats.md); reading and
// writing the file is omniprof/io/sensor_file.hpp.
#include <Eigen/Geometry>
#include <string>

namespace omniprof {

struct CameraGeometry {
  int width = 0;          ///< pixels
  int height = 0;         ///< pixels
  double pixel_size = 0;  ///< metres
  int bit_depth = 0;      ///< significant bits of a pixel (8..16); 0 = not stated
};

struct ExtractionSettings {
  int rays = 2048;        ///< radial directions over 360 degrees
  double threshold = 20;  ///< grey levels, in the image's own bit depth
  double r_min = 60;      ///< pixels from the mirror centre
  double r_max = 0;       ///< pixels; 0 in a config means "height / 2" until validated
};

/// The one sensor-file version this build reads and writes.
inline constexpr const char* kSensorFormat = "omniprof-sensor/1";
/// The largest image side a sensor file may state, pixels (bounds what a file can make
/// a reader allocate).
inline constexpr int kMaxImageSide = 1 << 16;

struct SensorConfig {
  std::string format = kSensorFormat;
  CameraGeometry camera;
  double magnification = 0;      ///< telecentric lens M
  double focal_length = 0;       ///< mirror focus F, metres (curvature a = 1 / 4F)
  Eigen::Vector2d center{0, 0};  ///< mirror centre (cx, cy), pixels
  double baseline = 0;           ///< b: mirror vertex to laser plane, metres
  double fan_start_deg = -45.0;  ///< laser fan, degrees of phi
  double fan_end_deg = 225.0;
  ExtractionSettings extraction;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();  ///< T_base_sensor

  double curvature() const { return 1.0 / (4.0 * focal_length); }
};

/// Throws ConfigError naming the first invalid key; what passes, the sensor file can hold.
void validate(const SensorConfig& config);

/// The paper's design (Table 4 curvature and baseline, M = 0.75, 7 um pixels) for a
/// camera of the given size with the mirror centre at the image centre.
SensorConfig default_sensor_config(int width = 2320, int height = 1728);

}  // namespace omniprof
