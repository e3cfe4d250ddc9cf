// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A reconstructed cloud against the ground truth of a simulated dataset:
// point-to-surface errors and how many of each frame's visible rays gave a point.
#include <cstdint>
#include <span>

#include "omniprof/core/cloud_point.hpp"
#include "omniprof/sim/scene_truth.hpp"

namespace omniprof {

struct CloudError {
  std::uint64_t points = 0;
  double rms = 0;  ///< metres, distance from each point to the nearest true surface
  double mean = 0;
  double median = 0;
  double p95 = 0;
  double p99 = 0;
  double max = 0;
  // Coverage: points of a frame / its rays_visible (truth.json), over frames with visible rays.
  std::uint64_t frames = 0;  ///< frames of the truth with visible rays
  double min_coverage = 0;
  double mean_coverage = 0;
  std::uint64_t frames_below_99 = 0;  ///< frames where fewer than 99% of the visible rays gave a point
};

/// Each point's distance is taken to the scene of its frame (CloudPoint::frame is the
/// truth's frame index), so moving scenes (board, strips) are judged frame by frame.
/// Points of frames the truth does not know are a ConfigError (key "frame").
CloudError evaluate_cloud(std::span<const CloudPoint> points, const SceneTruth& truth);

}  // namespace omniprof
