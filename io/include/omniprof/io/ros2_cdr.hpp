// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A minimal writer of ROS 2's wire format: OMG CDR (XCDR1), little endian, as rmw's
// Fast-CDR writes it. Shared by the live view (Foxglove WebSocket) and the MCAP writer.
//
// Layout rules it follows: a 4-byte encapsulation header {0x00, 0x01, 0x00, 0x00}
// (CDR_LE) starts the message; every primitive is aligned to its own size counted from
// the end of that header; a string is a uint32 length that includes the terminating NUL,
// the bytes and the NUL; a sequence is a uint32 element count and the elements; a bool
// is one byte. Nested structures add no padding of their own.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace omniprof {

class CdrWriter {
 public:
  /// Writes into `out`, cleared first; its capacity is reused (no allocation once warm).
  explicit CdrWriter(std::vector<std::uint8_t>& out);

  void write_bool(bool v) { write_u8(v ? 1 : 0); }
  void write_u8(std::uint8_t v) { out_.push_back(v); }
  void write_i32(std::int32_t v) { put(v); }
  void write_u32(std::uint32_t v) { put(v); }
  void write_f32(float v) { put(v); }
  void write_f64(double v) { put(v); }
  void write_string(std::string_view s);
  /// A sequence's element count; the caller writes the elements after it.
  void write_sequence_length(std::size_t n);
  /// A uint8[] (or byte[]) sequence: the count and the bytes.
  void write_bytes(std::span<const std::uint8_t> bytes);
  /// A uint8[] sequence of `n` bytes the caller fills in (packed records): the count is
  /// written and the bytes appended, zeroed; valid until the next write.
  std::span<std::uint8_t> write_bytes(std::size_t n);

  std::size_t size() const { return out_.size(); }

 private:
  template <typename T>
  void put(T v);
  void align(std::size_t n);

  std::vector<std::uint8_t>& out_;
};

}  // namespace omniprof
