// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/ros2_messages.hpp"

#include <array>
#include <cstddef>
#include <vector>

#include "cloud_fields.hpp"
#include "omniprof/io/ros2_cdr.hpp"

namespace omniprof {
namespace {

#define OMNIPROF_MSG_SEPARATOR \
  "================================================================================\n"
#define OMNIPROF_HEADER_DEPS                 \
  OMNIPROF_MSG_SEPARATOR                     \
  "MSG: std_msgs/Header\n"                   \
  "builtin_interfaces/Time stamp\n"          \
  "string frame_id\n" OMNIPROF_MSG_SEPARATOR \
  "MSG: builtin_interfaces/Time\n"           \
  "int32 sec\n"                              \
  "uint32 nanosec\n"

constexpr std::string_view kPointCloud2Text =
    "std_msgs/Header header\n"
    "uint32 height\n"
    "uint32 width\n"
    "PointField[] fields\n"
    "bool is_bigendian\n"
    "uint32 point_step\n"
    "uint32 row_step\n"
    "uint8[] data\n"
    "bool is_dense\n" OMNIPROF_HEADER_DEPS OMNIPROF_MSG_SEPARATOR
    "MSG: sensor_msgs/PointField\n"
    "uint8 INT8=1\n"
    "uint8 UINT8=2\n"
    "uint8 INT16=3\n"
    "uint8 UINT16=4\n"
    "uint8 INT32=5\n"
    "uint8 UINT32=6\n"
    "uint8 FLOAT32=7\n"
    "uint8 FLOAT64=8\n"
    "string name\n"
    "uint32 offset\n"
    "uint8 datatype\n"
    "uint32 count\n";

constexpr std::string_view kCompressedImageText =
    "std_msgs/Header header\n"
    "string format\n"
    "uint8[] data\n" OMNIPROF_HEADER_DEPS;

constexpr std::string_view kTfMessageText =
    "geometry_msgs/TransformStamped[] transforms\n" OMNIPROF_MSG_SEPARATOR
    "MSG: geometry_msgs/TransformStamped\n"
    "std_msgs/Header header\n"
    "string child_frame_id\n"
    "Transform transform\n" OMNIPROF_MSG_SEPARATOR
    "MSG: geometry_msgs/Transform\n"
    "Vector3 translation\n"
    "Quaternion rotation\n" OMNIPROF_MSG_SEPARATOR
    "MSG: geometry_msgs/Vector3\n"
    "float64 x\n"
    "float64 y\n"
    "float64 z\n" OMNIPROF_MSG_SEPARATOR
    "MSG: geometry_msgs/Quaternion\n"
    "float64 x 0\n"
    "float64 y 0\n"
    "float64 z 0\n"
    "float64 w 1\n" OMNIPROF_HEADER_DEPS;

#undef OMNIPROF_HEADER_DEPS
#undef OMNIPROF_MSG_SEPARATOR

PointFieldType point_field_type(detail::ScalarType type) {
  switch (type) {
    case detail::ScalarType::I32:
      return PointFieldType::Int32;
    case detail::ScalarType::U32:
      return PointFieldType::Uint32;
    case detail::ScalarType::F64:
      return PointFieldType::Float64;
    default:
      return PointFieldType::Float32;
  }
}

void write_header(CdrWriter& w, const Ros2Header& h) {
  // builtin_interfaces/Time: floor division, so that nanosec stays in [0, 1e9).
  std::int64_t sec = h.stamp_ns / 1'000'000'000;
  std::int64_t nsec = h.stamp_ns % 1'000'000'000;
  if (nsec < 0) {
    nsec += 1'000'000'000;
    --sec;
  }
  w.write_i32(static_cast<std::int32_t>(sec));
  w.write_u32(static_cast<std::uint32_t>(nsec));
  w.write_string(h.frame_id);
}

}  // namespace

const Ros2MessageType kPointCloud2Type{"sensor_msgs/msg/PointCloud2", kPointCloud2Text};
const Ros2MessageType kCompressedImageType{"sensor_msgs/msg/CompressedImage", kCompressedImageText};
const Ros2MessageType kTfMessageType{"tf2_msgs/msg/TFMessage", kTfMessageText};

std::span<const PointFieldSpec> cloud_point_fields() {
  // The file formats' record, so that a message's data is the bytes a PLY vertex holds.
  static const std::vector<PointFieldSpec> fields = [] {
    std::vector<PointFieldSpec> out;
    for (const detail::CloudField& f : detail::written_fields()) {
      out.push_back({f.name, static_cast<std::uint32_t>(f.offset), point_field_type(f.type)});
    }
    return out;
  }();
  return fields;
}

std::uint32_t cloud_point_step() { return detail::kPackedPointSize; }

void encode_point_cloud2(std::vector<std::uint8_t>& out, const Ros2Header& header,
                         std::span<const CloudPoint> points) {
  CdrWriter w(out);
  write_header(w, header);
  w.write_u32(1);
  w.write_u32(static_cast<std::uint32_t>(points.size()));
  const auto fields = cloud_point_fields();
  w.write_sequence_length(fields.size());
  for (const PointFieldSpec& f : fields) {
    w.write_string(f.name);
    w.write_u32(f.offset);
    w.write_u8(static_cast<std::uint8_t>(f.datatype));
    w.write_u32(1);
  }
  w.write_bool(false);
  const std::size_t bytes = points.size() * detail::kPackedPointSize;
  w.write_u32(cloud_point_step());
  w.write_u32(static_cast<std::uint32_t>(bytes));
  detail::pack_points(points, w.write_bytes(bytes).data());
  w.write_bool(true);
}

void encode_compressed_image(std::vector<std::uint8_t>& out, const Ros2Header& header,
                             std::string_view format, std::span<const std::uint8_t> data) {
  CdrWriter w(out);
  write_header(w, header);
  w.write_string(format);
  w.write_bytes(data);
}

void encode_tf_message(std::vector<std::uint8_t>& out, std::span<const Ros2Transform> transforms) {
  CdrWriter w(out);
  w.write_sequence_length(transforms.size());
  for (const Ros2Transform& t : transforms) {
    write_header(w, t.header);
    w.write_string(t.child_frame_id);
    const Eigen::Vector3d p = t.parent_T_child.translation();
    const Eigen::Quaterniond q(t.parent_T_child.rotation());
    for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) w.write_f64(v);
  }
}

}  // namespace omniprof
