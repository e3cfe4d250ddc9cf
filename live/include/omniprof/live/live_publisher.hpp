// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the instrument publishes on the live server: the current profile, the decimated
// world cloud, the transforms, the camera thumbnail and the status (docs/live.md).
// Every channel is rate-limited and encoded only when someone subscribes; publishing
// never waits for a client.
#include <Eigen/Geometry>
#include <memory>
#include <optional>

#include "omniprof/core/frame.hpp"
#include "omniprof/core/profile.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/live/live_server.hpp"
#include "omniprof/live/live_status.hpp"

namespace omniprof {

struct LivePublisherOptions {
  double profile_rate_hz = 0;              ///< current profile and transforms; 0: every frame
  double cloud_rate_hz = 2;                ///< the accumulated world cloud
  std::size_t cloud_max_points = 200'000;  ///< beyond it the cloud keeps every other point
  double image_rate_hz = 4;                ///< camera thumbnail
  int image_width = 640;                   ///< thumbnail width, pixels (never upscaled)
  int jpeg_quality = 80;
};

struct LivePublisherCounters {
  std::uint64_t frames = 0;    ///< publish_frame() calls
  std::uint64_t profiles = 0;  ///< profile messages published
  std::uint64_t clouds = 0;
  std::uint64_t images = 0;
  std::uint64_t cloud_points = 0;  ///< in the world cloud now
  std::uint64_t cloud_every = 1;   ///< one profile in this many goes into the world cloud
};

class LivePublisher {
 public:
  /// Advertises the channels on `server`; throws ConfigError for an invalid sensor.
  LivePublisher(LiveServer& server, const SensorConfig& sensor, LivePublisherOptions options = {});
  ~LivePublisher();
  LivePublisher(const LivePublisher&) = delete;
  LivePublisher& operator=(const LivePublisher&) = delete;

  /// One extracted frame; `world_base` is T_world_base at its time (nullopt: no odometry,
  /// it is left out of the world cloud). From one producer thread.
  void publish_frame(const FrameView& frame, const Profile& profile,
                     const std::optional<Eigen::Isometry3d>& world_base);
  /// The status message; the latest profile's counts and the cloud size are filled in.
  /// May be called from another thread than publish_frame().
  void publish_status(LiveStatus status);
  /// Sends the world cloud again when its rate allows, without a new frame: clients that
  /// join after a replay ended still see it. From the producer thread.
  void refresh();
  /// Empties the world cloud (a replay starting over).
  void reset_cloud();
  LivePublisherCounters counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniprof
