// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A frame paired with live odometry under the T_s rule (docs/odometry.md): the pose it got,
// or why it got none. The odometry driver produces it, the capture records it
// (frame_poses.csv, docs/formats.md).
#include <Eigen/Geometry>
#include <cstdint>

namespace omniprof {

enum class MatchStatus : std::uint8_t {
  Matched,         ///< `pose` interpolated between samples within T_s
  Unsynchronised,  ///< inside the span, but a neighbouring sample is farther than T_s
  NotYet,          ///< after the newest sample: odometry has not arrived yet
  TooOld,          ///< before the oldest sample kept (or no samples at all)
};

/// "matched", "unsynchronised", "not yet", "too old".
const char* to_string(MatchStatus status);

struct PoseMatch {
  MatchStatus status = MatchStatus::TooOld;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< valid when Matched
  std::int64_t before_ns = -1;                             ///< frame time minus the sample before (-1: none)
  std::int64_t after_ns = -1;                              ///< the sample after minus frame time (-1: none)
};

}  // namespace omniprof
