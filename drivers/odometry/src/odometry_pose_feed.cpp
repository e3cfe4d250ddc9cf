// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/odometry_pose_feed.hpp"

#include <algorithm>

#include "omniprof/core/clock.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/odometry/open_odometry.hpp"

namespace omniprof {

OdometryPoseFeed::OdometryPoseFeed(std::unique_ptr<OdometrySource> source, std::chrono::milliseconds latency)
    : source_(std::move(source)), latency_(latency) {
  if (!source_) throw ConfigError("odometry", "a pose feed needs an odometry source");
}

OdometryPoseFeed::OdometryPoseFeed(const std::string& uri, std::chrono::milliseconds latency)
    : OdometryPoseFeed(open_odometry(uri), latency) {}

bool OdometryPoseFeed::wait_ready(std::chrono::milliseconds timeout) {
  return source_->wait_until(
      [](const OdometryHealth& h) { return h.buffer.accepted > 0 && h.clock_offset_ns.has_value(); },
      timeout);
}

FramePose OdometryPoseFeed::pose_for(const FrameInfo& frame) {
  // Wait at most until the frame's time + T_s + latency: by then the sample after it has
  // arrived or will not be within T_s of it anyway.
  const std::int64_t until = frame.host_timestamp_ns + source_->config().buffer.sync_threshold_ns +
                             std::chrono::nanoseconds(latency_).count();
  const auto wait =
      std::chrono::milliseconds(std::max<std::int64_t>(0, (until - monotonic_now_ns()) / 1'000'000));
  FramePose out{source_->match_host_time(frame.host_timestamp_ns, wait), std::nullopt};
  if (out.match.status == MatchStatus::Matched)
    out.encoder_ticks = source_->encoder_ticks_at(out.match.pose.translation());
  return out;
}

PoseFeedHealth OdometryPoseFeed::health() const {
  const OdometryHealth h = source_->health();
  PoseFeedHealth out;
  out.connected = h.connected;
  out.samples = h.buffer.accepted;
  out.matched = h.buffer.matched;
  out.unmatched = h.buffer.unmatched;
  out.gaps = h.buffer.gaps;
  out.longest_gap_ns = h.buffer.longest_gap_ns;
  out.duplicates = h.buffer.duplicates;
  out.out_of_order = h.buffer.out_of_order;
  out.invalid = h.buffer.invalid;
  out.time_outliers = h.time_outliers;
  out.malformed = h.decoder.malformed;
  out.reconnects = h.reconnects;
  out.sync_threshold_ns = source_->config().buffer.sync_threshold_ns;
  out.clock_offset_ns = h.clock_offset_ns;
  out.last_receive_ns = h.last_receive_ns;
  out.last_error = h.last_error;
  return out;
}

}  // namespace omniprof
