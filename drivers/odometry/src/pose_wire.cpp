// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/pose_wire.hpp"

#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>

namespace omniprof {
namespace {

constexpr double kQuaternionTolerance = 1e-4;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

PoseParseResult validated(std::int64_t t, const std::array<double, 7>& v) {
  PoseParseResult r;
  for (const double d : v) {
    if (!std::isfinite(d)) {
      r.status = PoseParse::NotFinite;
      return r;
    }
  }
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1.0) > kQuaternionTolerance) {
    r.status = PoseParse::BadQuaternion;
    return r;
  }
  r.status = PoseParse::Ok;
  r.sample.timestamp_ns = t;
  r.sample.position = Eigen::Vector3d(v[0], v[1], v[2]);
  r.sample.rotation = q.normalized();
  return r;
}

template <typename T>
void put_le(std::uint8_t* out, T value) {
  static_assert(std::endian::native == std::endian::little, "the wire format is little endian");
  std::memcpy(out, &value, sizeof value);
}

template <typename T>
T get_le(const std::uint8_t* in) {
  T value;
  std::memcpy(&value, in, sizeof value);
  return value;
}

}  // namespace

const char* to_string(PoseParse status) {
  switch (status) {
    case PoseParse::Ok:
      return "ok";
    case PoseParse::Ignored:
      return "ignored";
    case PoseParse::Malformed:
      return "malformed";
    case PoseParse::NotFinite:
      return "not finite";
    case PoseParse::BadQuaternion:
      return "not a unit quaternion";
    case PoseParse::BadChecksum:
      return "bad checksum";
  }
  return "?";
}

PoseParseResult parse_pose_line(std::string_view line) {
  line = trim(line);
  if (line.empty() || line.front() == '#' || line.starts_with("timestamp_ns"))
    return {PoseParse::Ignored, {}};
  std::array<std::string_view, 8> fields;
  std::size_t n = 0;
  while (true) {
    const auto comma = line.find(',');
    if (n == fields.size()) return {PoseParse::Malformed, {}};
    fields[n++] = trim(line.substr(0, comma));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  if (n != fields.size()) return {PoseParse::Malformed, {}};
  std::int64_t t = 0;
  {
    const auto f = fields[0];
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), t);
    if (f.empty() || ec != std::errc() || end != f.data() + f.size()) return {PoseParse::Malformed, {}};
  }
  std::array<double, 7> v{};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto f = fields[i + 1];
    // from_chars reads "nan" and "inf" as numbers; validated() then reports them.
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v[i]);
    if (f.empty() || end != f.data() + f.size() ||
        (ec != std::errc() && ec != std::errc::result_out_of_range)) {
      return {PoseParse::Malformed, {}};
    }
    if (ec == std::errc::result_out_of_range) return {PoseParse::NotFinite, {}};
  }
  return validated(t, v);
}

std::string format_pose_line(const PoseSample& s) {
  const auto& p = s.position;
  const auto& q = s.rotation;
  return fmt::format("{},{},{},{},{},{},{},{}\n", s.timestamp_ns, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(),
                     q.z());
}

std::array<std::uint8_t, pose_packet::kSize> encode_pose_packet(const PoseSample& s) {
  using namespace pose_packet;
  std::array<std::uint8_t, kSize> out{};
  std::memcpy(out.data(), kMagic.data(), kMagic.size());
  out[4] = kVersion;
  out[5] = 0;
  put_le<std::uint16_t>(out.data() + 6, static_cast<std::uint16_t>(kPayloadSize));
  put_le<std::int64_t>(out.data() + 8, s.timestamp_ns);
  const std::array<double, 7> v{s.position.x(), s.position.y(), s.position.z(), s.rotation.w(),
                                s.rotation.x(), s.rotation.y(), s.rotation.z()};
  for (std::size_t i = 0; i < v.size(); ++i) put_le<double>(out.data() + 16 + 8 * i, v[i]);
  put_le<std::uint32_t>(out.data() + kHeaderSize + kPayloadSize,
                        crc32(std::span<const std::uint8_t>(out.data(), kHeaderSize + kPayloadSize)));
  return out;
}

PoseParseResult decode_pose_packet(std::span<const std::uint8_t> packet) {
  using namespace pose_packet;
  if (packet.size() != kSize || std::memcmp(packet.data(), kMagic.data(), kMagic.size()) != 0 ||
      packet[4] != kVersion || packet[5] != 0 || get_le<std::uint16_t>(packet.data() + 6) != kPayloadSize) {
    return {PoseParse::Malformed, {}};
  }
  if (get_le<std::uint32_t>(packet.data() + kHeaderSize + kPayloadSize) !=
      crc32(packet.first(kHeaderSize + kPayloadSize))) {
    return {PoseParse::BadChecksum, {}};
  }
  std::array<double, 7> v{};
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = get_le<double>(packet.data() + 16 + 8 * i);
  return validated(get_le<std::int64_t>(packet.data() + 8), v);
}

}  // namespace omniprof
