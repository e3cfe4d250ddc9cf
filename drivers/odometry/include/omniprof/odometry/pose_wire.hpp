// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The two wire formats of live odometry (docs/odometry.md):
//   line:   "timestamp_ns,x,y,z,qw,qx,qy,qz\n" in ASCII, as odometry.csv;
//   binary: 76-byte packets "OPOS", version, flags, length, payload, CRC-32.
// Parsing never throws: every input yields a sample or a reason, so garbage
// on a socket only bumps a counter.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "omniprof/core/pose.hpp"
#include "omniprof/io/crc32.hpp"  // the packets' checksum

namespace omniprof {

enum class PoseWireFormat : std::uint8_t { Line, Binary };

enum class PoseParse : std::uint8_t {
  Ok,             ///< `sample` is valid
  Ignored,        ///< a blank line, a '#' comment or the CSV header
  Malformed,      ///< wrong field count, not a number, bad magic/length/version
  NotFinite,      ///< NaN or infinity in a field
  BadQuaternion,  ///< |q| off 1 by more than 1e-4 (the odometry.csv tolerance)
  BadChecksum,    ///< binary packet whose CRC does not match
};

const char* to_string(PoseParse status);

struct PoseParseResult {
  PoseParse status = PoseParse::Malformed;
  PoseSample sample;  ///< rotation normalised
};

/// One line without its terminator (a trailing '\r' is tolerated).
PoseParseResult parse_pose_line(std::string_view line);
/// The line for `sample`, '\n' included; doubles printed round-trip exact.
std::string format_pose_line(const PoseSample& sample);

namespace pose_packet {
inline constexpr std::array<std::uint8_t, 4> kMagic{'O', 'P', 'O', 'S'};
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kHeaderSize = 8;    ///< magic, version, flags, u16 payload length
inline constexpr std::size_t kPayloadSize = 64;  ///< i64 timestamp + 7 doubles
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kSize = kHeaderSize + kPayloadSize + kCrcSize;
}  // namespace pose_packet

std::array<std::uint8_t, pose_packet::kSize> encode_pose_packet(const PoseSample& sample);
/// Exactly one packet.
PoseParseResult decode_pose_packet(std::span<const std::uint8_t> packet);

}  // namespace omniprof
