// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// How the virtual sensor answers to exposure and gain, and how reflective the scene is
// where the laser falls (docs/simulation.md, "Exposure"): the levels of RenderSettings
// hold at the reference exposure and 0 dB; line and ambient scale with exposure times
// gain, read noise with the gain, and everything saturates at full scale.
#include <vector>

#include "omniprof/core/exposure.hpp"

namespace omniprof {

/// A stretch of the drive (world x of the sensor, metres) whose walls reflect the laser
/// `factor` times as much as elsewhere: a white stretch > 1, a black one < 1.
struct ReflectivityStretch {
  double from_x = 0;
  double to_x = 0;
  double factor = 1;
};

/// Fan angles phi (degrees, the laser plane's, as Lath::phi_deg) whose surfaces reflect
/// `factor` times as much: targets side by side.
struct ReflectivitySector {
  double from_deg = 0;
  double to_deg = 0;
  double factor = 1;
};

struct ExposureResponse {
  double reference_us = 1000;  ///< exposure at which RenderSettings' levels hold
  double max_us = 100000;      ///< longest exposure the virtual camera takes
  double max_gain_db = 24;     ///< gain range [0, max_gain_db]
  std::vector<ReflectivityStretch> stretches;
  std::vector<ReflectivitySector> sectors;
};

/// Line factor of a stretch at drive position x (1 outside every stretch).
double stretch_factor(const ExposureResponse& response, double x);
/// Line factor of a sector at fan angle phi, radians (1 outside every sector).
double sector_factor(const ExposureResponse& response, double phi);

/// Signal scaling of a setting: exposure / reference times the gain factor.
inline double exposure_scale(const ExposureResponse& response, const ExposureSetting& s) {
  return exposure_brightness(s) / response.reference_us;
}

}  // namespace omniprof
