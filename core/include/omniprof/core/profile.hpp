// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One frame's laser peaks: at most one per radial direction (docs/model.md).
#include <cstdint>
#include <vector>

#include "omniprof/core/frame.hpp"

namespace omniprof {

struct Peak {
  std::int32_t ray = 0;    ///< ray index i, angle 2 pi i / N
  double radius = 0;       ///< subpixel radius from the mirror centre, pixels
  float intensity = 0;     ///< peak grey level (background subtracted)
  float width = 0;         ///< window width used for the centre of mass, pixels
  float sum = 0;           ///< background-subtracted intensity sum over the window
  float sigma = 0;         ///< predicted 1-sigma uncertainty of `radius`, pixels
  bool saturated = false;  ///< the peak reached the sensor's maximum value
  bool ambiguous = false;  ///< another peak above threshold lies on the same ray
};

/// A peak a ray held but did not report (ExtractorOptions::keep_rejected).
struct RejectedPeak {
  std::int32_t ray = 0;
  float radius = 0;     ///< rough centre, pixels from the mirror centre
  float intensity = 0;  ///< above the local background
};

struct Profile {
  FrameInfo frame;      ///< index and timestamps of the source frame
  int rays_total = 0;   ///< N
  int rays_in_fan = 0;  ///< rays processed
  int rays_with_peak = 0;
  int rays_without_peak = 0;  ///< in-fan rays with no peak
  int saturated = 0;
  int ambiguous = 0;
  std::vector<Peak> peaks;             ///< ordered by ray; capacity kept across frames
  std::vector<RejectedPeak> rejected;  ///< only with ExtractorOptions::keep_rejected
};

}  // namespace omniprof
