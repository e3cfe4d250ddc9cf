// SPDX-License-Identifier: BSD-3-Clause
// The odometry wire protocols (line and binary), as a stream and as datagrams.
#include <cstddef>
#include <cstdint>
#include <span>

#include "omniprof/odometry/pose_stream_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto format = data[0] % 2 == 0 ? omniprof::PoseWireFormat::Line : omniprof::PoseWireFormat::Binary;
  const std::span<const char> bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  const auto sink = [](const omniprof::PoseSample&) {};
  omniprof::PoseStreamDecoder stream(format);
  // Split at a byte-chosen point so partial lines and packets are exercised.
  const std::size_t cut = bytes.empty() ? 0 : data[0] % bytes.size();
  stream.feed(bytes.first(cut), sink);
  stream.feed(bytes.subspan(cut), sink);
  omniprof::PoseStreamDecoder datagrams(format);
  datagrams.feed_datagram(bytes, sink);
  return 0;
}
