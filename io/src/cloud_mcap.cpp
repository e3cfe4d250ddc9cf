// SPDX-License-Identifier: BSD-3-Clause
// MCAP, ROS 2 profile: one sensor_msgs/msg/PointCloud2 a profile in the sensor frame,
// world -> base on /tf each frame and base -> sensor on /tf_static, encoded by the
// messages the live view publishes (omniprof/io/ros2_messages.hpp).
#include <string>

#include "cloud_formats.hpp"
#include "mcap_writer.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/ros2_messages.hpp"

namespace omniprof {
namespace {

constexpr const char* kWorld = "world";
constexpr const char* kBase = "base";
constexpr const char* kSensor = "sensor";

// rosbag2's offered_qos_profiles: reliable, keep-all; durability 1 (transient local)
// for /tf_static so late subscribers get the mount, 2 (volatile) otherwise.
std::string qos_profile(int durability) {
  constexpr const char* kInfinite = "\n    sec: 9223372036\n    nsec: 854775807";
  return std::string("- history: 3\n  depth: 0\n  reliability: 1\n  durability: ") +
         std::to_string(durability) + "\n  deadline:" + kInfinite + "\n  lifespan:" + kInfinite +
         "\n  liveliness: 1\n  liveliness_lease_duration:" + kInfinite +
         "\n  avoid_ros_namespace_conventions: false\n";
}

McapWriter::Metadata qos(int durability) { return {{"offered_qos_profiles", qos_profile(durability)}}; }

std::uint16_t add_schema(McapWriter& mcap, const Ros2MessageType& type) {
  return mcap.add_schema(type.name, "ros2msg", type.definition);
}

class McapCloudWriter final : public CloudWriter {
 public:
  McapCloudWriter(const std::filesystem::path& path, const CloudWriterOptions& o)
      : mcap_(path, {}), base_sensor_(o.base_sensor) {
    const auto cloud = add_schema(mcap_, kPointCloud2Type);
    const auto tf = add_schema(mcap_, kTfMessageType);
    // The live view's topic for the same message (docs/live.md).
    profile_channel_ = mcap_.add_channel(cloud, "/omniprof/profile", "cdr", qos(2));
    tf_channel_ = mcap_.add_channel(tf, "/tf", "cdr", qos(2));
    tf_static_channel_ = mcap_.add_channel(tf, "/tf_static", "cdr", qos(1));
  }

  void begin_frame(const CloudFrame& frame) override {
    flush_frame();
    if (frame.timestamp_ns < 0) throw Error("MCAP: frame timestamps must not be negative");
    frame_ = frame;
    in_frame_ = true;
    sensor_world_ = (frame.world_base * base_sensor_).inverse();
    if (!static_written_) {
      publish_tf(tf_static_channel_, {{frame.timestamp_ns, kBase}, kSensor, base_sensor_});
      static_written_ = true;
    }
    publish_tf(tf_channel_, {{frame.timestamp_ns, kWorld}, kBase, frame.world_base});
  }

  void write(std::span<const CloudPoint> points) override {
    if (!in_frame_) throw Error("MCAP: points written outside a frame; the writer needs each frame's pose");
    for (CloudPoint p : points) {
      const Eigen::Vector3d s = sensor_world_ * Eigen::Vector3d(p.x, p.y, p.z);
      p.x = static_cast<float>(s.x());
      p.y = static_cast<float>(s.y());
      p.z = static_cast<float>(s.z());
      sensor_points_.push_back(p);
    }
    points_ += points.size();
  }

  void commit() override {
    flush_frame();
    mcap_.commit();
  }

 private:
  void publish(std::uint16_t channel) {
    const auto time = static_cast<std::uint64_t>(frame_.timestamp_ns);
    mcap_.write_message(channel, time, time, message_);
  }

  void publish_tf(std::uint16_t channel, const Ros2Transform& t) {
    encode_tf_message(message_, std::span(&t, 1));
    publish(channel);
  }

  void flush_frame() {
    if (!in_frame_) return;
    encode_point_cloud2(message_, {frame_.timestamp_ns, kSensor}, sensor_points_);
    publish(profile_channel_);
    sensor_points_.clear();
    in_frame_ = false;
  }

  McapWriter mcap_;
  Eigen::Isometry3d base_sensor_;
  std::uint16_t profile_channel_ = 0, tf_channel_ = 0, tf_static_channel_ = 0;
  CloudFrame frame_;
  Eigen::Isometry3d sensor_world_ = Eigen::Isometry3d::Identity();
  bool in_frame_ = false, static_written_ = false;
  std::vector<CloudPoint> sensor_points_;  // capacities kept from frame to frame
  std::vector<std::uint8_t> message_;
};

}  // namespace

std::unique_ptr<CloudWriter> detail::make_mcap_writer(const std::filesystem::path& path,
                                                      const CloudWriterOptions& options) {
  return std::make_unique<McapCloudWriter>(path, options);
}

}  // namespace omniprof
