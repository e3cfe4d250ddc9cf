// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/sim/exposure_response.hpp"

#include <cmath>
#include <numbers>

namespace omniprof {

double stretch_factor(const ExposureResponse& response, double x) {
  for (const ReflectivityStretch& s : response.stretches) {
    if (x >= s.from_x && x < s.to_x) return s.factor;
  }
  return 1.0;
}

double sector_factor(const ExposureResponse& response, double phi) {
  double deg = phi * 180.0 / std::numbers::pi;
  deg -= 360.0 * std::floor(deg / 360.0);
  for (const ReflectivitySector& s : response.sectors) {
    double from = s.from_deg - 360.0 * std::floor(s.from_deg / 360.0);
    double span = s.to_deg - s.from_deg;
    double d = deg - from;
    if (d < 0) d += 360.0;
    if (d < span) return s.factor;
  }
  return 1.0;
}

}  // namespace omniprof
