// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Instrument's PoseFeed over a live OdometrySource: each frame is paired with the pose
// at its arrival time through the PoseBuffer's T_s rule, waiting (bounded) for a sample
// still in flight.
#include <chrono>
#include <memory>
#include <string>

#include "omniprof/acquisition/pose_feed.hpp"
#include "omniprof/odometry/odometry_source.hpp"

namespace omniprof {

class OdometryPoseFeed final : public PoseFeed {
 public:
  /// `latency` is how long past a frame's time plus T_s a frame may wait for the sample
  /// after it.
  OdometryPoseFeed(std::unique_ptr<OdometrySource> source, std::chrono::milliseconds latency);
  /// Opens the link by URI (open_odometry(), docs/odometry.md).
  OdometryPoseFeed(const std::string& uri, std::chrono::milliseconds latency);

  std::string describe() const override { return source_->describe(); }
  bool wait_ready(std::chrono::milliseconds timeout) override;
  FramePose pose_for(const FrameInfo& frame) override;
  PoseFeedHealth health() const override;
  OdometrySource& source() { return *source_; }

 private:
  std::unique_ptr<OdometrySource> source_;
  std::chrono::milliseconds latency_;
};

}  // namespace omniprof
