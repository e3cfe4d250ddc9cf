// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The ROS 2 messages OmniProf publishes (live view) and records (MCAP): their names, their
// `ros2msg` definitions (the .msg text followed by every type it depends on, each after a
// line of 80 '=' and "MSG: package/Type", as rosbag2 stores them) and CDR encoders
// (omniprof/io/ros2_cdr.hpp). docs/live.md lists the channels that carry them.
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "omniprof/core/cloud_point.hpp"

namespace omniprof {

/// A message type: its ROS 2 name ("sensor_msgs/msg/PointCloud2") and ros2msg definition.
struct Ros2MessageType {
  std::string_view name;
  std::string_view definition;
};

extern const Ros2MessageType kPointCloud2Type;
extern const Ros2MessageType kCompressedImageType;
extern const Ros2MessageType kTfMessageType;

/// sensor_msgs/PointField datatypes.
enum class PointFieldType : std::uint8_t { Int32 = 5, Uint32 = 6, Float32 = 7, Float64 = 8 };

struct PointFieldSpec {
  std::string_view name;
  std::uint32_t offset = 0;
  PointFieldType datatype = PointFieldType::Float32;
};

/// The PointCloud2 fields of a point: the record of the PLY and PCD files (docs/formats.md),
/// x y z intensity (FLOAT32), ray frame (INT32), range_sigma (FLOAT32), time (FLOAT64, the
/// frame's timestamp in seconds); point_step cloud_point_step().
std::span<const PointFieldSpec> cloud_point_fields();
std::uint32_t cloud_point_step();

/// One header: stamp (ns since the epoch of the data's clock) and frame id.
struct Ros2Header {
  std::int64_t stamp_ns = 0;
  std::string_view frame_id;
};

/// PointCloud2 of `points` (height 1, width = points, dense, little endian) into `out`.
void encode_point_cloud2(std::vector<std::uint8_t>& out, const Ros2Header& header,
                         std::span<const CloudPoint> points);

/// CompressedImage: `format` is "jpeg" or "png", `data` the encoded image.
void encode_compressed_image(std::vector<std::uint8_t>& out, const Ros2Header& header,
                             std::string_view format, std::span<const std::uint8_t> data);

/// One geometry_msgs/TransformStamped: `parent_T_child` maps child coordinates to parent ones.
struct Ros2Transform {
  Ros2Header header;  ///< frame_id: the parent frame
  std::string_view child_frame_id;
  Eigen::Isometry3d parent_T_child = Eigen::Isometry3d::Identity();
};

/// tf2_msgs/TFMessage of `transforms` into `out`.
void encode_tf_message(std::vector<std::uint8_t>& out, std::span<const Ros2Transform> transforms);

}  // namespace omniprof
