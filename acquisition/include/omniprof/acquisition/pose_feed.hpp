// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Live odometry as the Instrument needs it: each frame paired with the robot's pose at its
// arrival (the T_s rule, docs/odometry.md), and the link's health. The odometry driver
// implements it over an OdometrySource (omniprof/odometry/odometry_pose_feed.hpp); the
// Instrument records every frame's match (frame_poses.csv, odometry.csv, docs/formats.md).
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "omniprof/core/frame.hpp"
#include "omniprof/core/pose_match.hpp"

namespace omniprof {

/// A frame's pairing with the odometry.
struct FramePose {
  PoseMatch match;
  std::optional<double> encoder_ticks;  ///< the encoder count at the frame, for a tick-counting link
};

/// One row of frame_poses.csv.
struct FramePoseRecord {
  FrameInfo frame;
  FramePose pose;
};

struct PoseFeedHealth {
  bool connected = false;
  std::uint64_t samples = 0;    ///< accepted
  std::uint64_t matched = 0;    ///< frames
  std::uint64_t unmatched = 0;  ///< frames
  std::uint64_t gaps = 0;
  std::int64_t longest_gap_ns = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t invalid = 0;
  std::uint64_t time_outliers = 0;  ///< samples rejected for an absurd time stamp
  std::uint64_t malformed = 0;
  std::uint64_t reconnects = 0;
  std::int64_t sync_threshold_ns = 0;           ///< T_s
  std::optional<std::int64_t> clock_offset_ns;  ///< host = sender + offset, once known
  std::optional<std::int64_t> last_receive_ns;  ///< host monotonic time of the last sample
  std::string last_error;                       ///< why the link last went down
};

class PoseFeed {
 public:
  virtual ~PoseFeed() = default;

  /// "tcp://127.0.0.1:5000"...
  virtual std::string describe() const = 0;
  /// Blocks until samples arrive and the clock offset is known, at most `timeout`; false
  /// when the link is not ready by then (frames are flagged until it is).
  virtual bool wait_ready(std::chrono::milliseconds timeout) = 0;
  /// The pose of a frame; may wait briefly for odometry still in flight. Frames come in
  /// order from one thread.
  virtual FramePose pose_for(const FrameInfo& frame) = 0;
  virtual PoseFeedHealth health() const = 0;
};

}  // namespace omniprof
