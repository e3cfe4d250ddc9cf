// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Turns the bytes of a stream (TCP) or of datagrams (UDP) into pose samples:
// partial lines and packets wait for the rest, oversized lines are dropped up
// to the next newline, a binary stream resynchronises on the next magic.
// Buffers are sized once; nothing is allocated per sample.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "omniprof/odometry/pose_wire.hpp"

namespace omniprof {

struct DecoderCounters {
  std::uint64_t samples = 0;
  std::uint64_t malformed = 0;  ///< Malformed, NotFinite, BadQuaternion
  std::uint64_t bad_checksum = 0;
  std::uint64_t oversized = 0;      ///< lines over max_line, datagrams over max_datagram
  std::uint64_t skipped_bytes = 0;  ///< binary bytes dropped while resynchronising
};

class PoseStreamDecoder {
 public:
  using Sink = std::function<void(const PoseSample&)>;

  explicit PoseStreamDecoder(PoseWireFormat format, std::size_t max_line = 256);

  /// Stream bytes; `sink` gets every complete sample.
  void feed(std::span<const char> bytes, const Sink& sink);
  /// One datagram: its end also ends a line; a partial packet is malformed.
  void feed_datagram(std::span<const char> bytes, const Sink& sink);
  /// Counts a datagram dropped unread because it exceeded the receive limit.
  void drop_oversized() { ++counters_.oversized; }
  /// Forgets a partial line or packet (a new connection starts clean).
  void reset();
  const DecoderCounters& counters() const { return counters_; }
  PoseWireFormat format() const { return format_; }

 private:
  void line_done(const Sink& sink);
  void feed_binary(const Sink& sink);
  void count(PoseParse status);

  PoseWireFormat format_;
  std::size_t max_line_;
  std::string line_;
  bool discarding_ = false;
  std::vector<std::uint8_t> packet_;
  DecoderCounters counters_;
};

}  // namespace omniprof
