// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/live/live_publisher.hpp"

#include <atomic>
#include <mutex>

#include "camera_thumbnail.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/reconstruction.hpp"
#include "omniprof/io/ros2_messages.hpp"
#include "omniprof/live/live_buffer_pool.hpp"

namespace omniprof {
namespace {

/// Lets an event through at most `hz` times a second (0: always).
class RateGate {
 public:
  explicit RateGate(double hz) : period_ns_(hz > 0 ? static_cast<std::int64_t>(1e9 / hz) : 0) {}
  bool due(std::int64_t now_ns) {
    if (now_ns < next_ns_) return false;
    next_ns_ = now_ns + period_ns_;
    return true;
  }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
};

LiveChannel ros2_channel(std::string topic, const Ros2MessageType& type) {
  return {std::move(topic), "cdr", std::string(type.name), std::string(type.definition), "ros2msg"};
}

// Halves the cloud in place, keeping every other point: it stays spread over the whole swath.
void thin(std::vector<CloudPoint>& cloud) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < cloud.size(); i += 2) cloud[kept++] = cloud[i];
  cloud.resize(kept);
}

}  // namespace

class LivePublisher::Impl {
 public:
  Impl(LiveServer& server, const SensorConfig& sensor, const LivePublisherOptions& o)
      : server_(server),
        options_(o),
        sensor_(sensor),
        reconstructor_(sensor),
        thumbnail_(sensor, o.image_width, o.jpeg_quality),
        profile_gate_(o.profile_rate_hz),
        cloud_gate_(o.cloud_rate_hz),
        image_gate_(o.image_rate_hz) {
    if (o.cloud_max_points < 2) throw ConfigError("cloud_max_points", "must be at least 2");
    if (o.image_width < 16) throw ConfigError("image_width", "must be at least 16 pixels");
    profile_id_ = server.add_channel(ros2_channel("/omniprof/profile", kPointCloud2Type));
    cloud_id_ = server.add_channel(ros2_channel("/omniprof/cloud", kPointCloud2Type));
    tf_id_ = server.add_channel(ros2_channel("/tf", kTfMessageType));
    image_id_ = server.add_channel(ros2_channel("/omniprof/image", kCompressedImageType));
    status_id_ = server.add_channel(
        {"/omniprof/status", "json", "omniprof.Status", live_status_schema(), "jsonschema"});
    profile_points_.reserve(static_cast<std::size_t>(sensor.extraction.rays));
    cloud_.reserve(o.cloud_max_points + static_cast<std::size_t>(sensor.extraction.rays));
  }

  void frame(const FrameView& view, const Profile& p, const std::optional<Eigen::Isometry3d>& world_base) {
    const std::int64_t now = monotonic_now_ns();
    const std::int64_t stamp = p.frame.device_timestamp_ns;
    ++counters_.frames;
    rays_with_peak_.store(p.rays_with_peak);
    rays_in_fan_.store(p.rays_in_fan);
    saturated_.store(p.saturated);
    if (world_base) accumulate(p, *world_base);
    if (profile_gate_.due(now)) {
      publish_profile(p, stamp);
      publish_tf(world_base, stamp);
    }
    publish_cloud(now, stamp);
    if (image_gate_.due(now) && server_.has_subscribers(image_id_)) {
      thumbnail_.render(view, p, jpeg_);
      send(image_id_, stamp, [&](auto& out) {
        encode_compressed_image(out, {stamp, "sensor"}, "jpeg", jpeg_);
      });
      ++counters_.images;
    }
  }

  void publish_cloud(std::int64_t now, std::int64_t stamp) {
    if (!cloud_gate_.due(now) || !server_.has_subscribers(cloud_id_)) return;
    send(cloud_id_, stamp, [&](auto& out) { encode_point_cloud2(out, {stamp, "world"}, cloud_); });
    last_stamp_ = stamp;
    ++counters_.clouds;
  }

  void refresh() { publish_cloud(monotonic_now_ns(), last_stamp_); }

  void status(LiveStatus s) {
    s.rays_with_peak = rays_with_peak_.load();
    s.rays_in_fan = rays_in_fan_.load();
    s.saturated_share =
        s.rays_with_peak > 0 ? static_cast<double>(saturated_.load()) / s.rays_with_peak : 0.0;
    s.cloud_points = cloud_points_.load();
    if (!server_.has_subscribers(status_id_)) return;
    const std::lock_guard lock(status_mutex_);
    const std::string text = to_json_text(s);
    auto buffer = status_pool_.acquire();
    buffer->assign(text.begin(), text.end());
    server_.publish(status_id_, monotonic_now_ns(), std::move(buffer));
  }

  void reset_cloud() {
    cloud_.clear();
    counters_.cloud_every = 1;
    cloud_points_.store(0);
  }

  LivePublisherCounters counters() const {
    LivePublisherCounters c = counters_;
    c.cloud_points = cloud_points_.load();
    return c;
  }

 private:
  template <typename Encode>
  void send(LiveServer::ChannelId id, std::int64_t stamp, Encode encode) {
    auto buffer = pool_.acquire();
    encode(*buffer);
    server_.publish(id, stamp, std::move(buffer));
  }

  void accumulate(const Profile& p, const Eigen::Isometry3d& world_base) {
    if (accumulated_++ % counters_.cloud_every != 0) return;
    reconstructor_.to_world(p, world_base, cloud_);
    if (cloud_.size() > options_.cloud_max_points) {
      thin(cloud_);
      counters_.cloud_every *= 2;
    }
    cloud_points_.store(cloud_.size());
  }

  void publish_profile(const Profile& p, std::int64_t stamp) {
    if (!server_.has_subscribers(profile_id_)) return;
    profile_points_.clear();
    reconstructor_.to_sensor(p, profile_points_);
    send(profile_id_, stamp, [&](auto& out) {
      encode_point_cloud2(out, {stamp, "sensor"}, profile_points_);
    });
    ++counters_.profiles;
  }

  void publish_tf(const std::optional<Eigen::Isometry3d>& world_base, std::int64_t stamp) {
    if (!server_.has_subscribers(tf_id_)) return;
    transforms_[0] = {{stamp, "base"}, "sensor", sensor_.mount};
    transforms_[1] = {{stamp, "world"}, "base", world_base.value_or(Eigen::Isometry3d::Identity())};
    const std::size_t n = world_base ? 2 : 1;  // without odometry the world frame is unknown
    send(tf_id_, stamp, [&](auto& out) { encode_tf_message(out, std::span(transforms_.data(), n)); });
  }

  LiveServer& server_;
  LivePublisherOptions options_;
  SensorConfig sensor_;
  Reconstructor reconstructor_;
  live::CameraThumbnail thumbnail_;
  RateGate profile_gate_, cloud_gate_, image_gate_;
  LiveServer::ChannelId profile_id_ = 0, cloud_id_ = 0, tf_id_ = 0, image_id_ = 0, status_id_ = 0;
  LiveBufferPool pool_;  // producer thread
  std::vector<CloudPoint> profile_points_;
  std::vector<CloudPoint> cloud_;
  std::vector<std::uint8_t> jpeg_;
  std::array<Ros2Transform, 2> transforms_;
  std::uint64_t accumulated_ = 0;
  std::int64_t last_stamp_ = 0;
  LivePublisherCounters counters_;
  std::atomic<int> rays_with_peak_{0}, rays_in_fan_{0}, saturated_{0};
  std::atomic<std::uint64_t> cloud_points_{0};
  std::mutex status_mutex_;
  LiveBufferPool status_pool_;  // under status_mutex_
};

LivePublisher::LivePublisher(LiveServer& server, const SensorConfig& sensor, LivePublisherOptions options)
    : impl_(std::make_unique<Impl>(server, sensor, options)) {}
LivePublisher::~LivePublisher() = default;

void LivePublisher::publish_frame(const FrameView& frame, const Profile& profile,
                                  const std::optional<Eigen::Isometry3d>& world_base) {
  impl_->frame(frame, profile, world_base);
}
void LivePublisher::publish_status(LiveStatus status) { impl_->status(std::move(status)); }
void LivePublisher::refresh() { impl_->refresh(); }
void LivePublisher::reset_cloud() { impl_->reset_cloud(); }
LivePublisherCounters LivePublisher::counters() const { return impl_->counters(); }

}  // namespace omniprof
