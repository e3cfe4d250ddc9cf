// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/pose_stream_decoder.hpp"

#include <algorithm>

namespace omniprof {

PoseStreamDecoder::PoseStreamDecoder(PoseWireFormat format, std::size_t max_line)
    : format_(format), max_line_(max_line) {
  line_.reserve(max_line_ + 1);
  packet_.reserve(pose_packet::kSize * 2);
}

void PoseStreamDecoder::reset() {
  line_.clear();
  discarding_ = false;
  packet_.clear();
}

void PoseStreamDecoder::count(PoseParse status) {
  switch (status) {
    case PoseParse::Ok:
      ++counters_.samples;
      break;
    case PoseParse::Ignored:
      break;
    case PoseParse::BadChecksum:
      ++counters_.bad_checksum;
      break;
    case PoseParse::Malformed:
    case PoseParse::NotFinite:
    case PoseParse::BadQuaternion:
      ++counters_.malformed;
      break;
  }
}

void PoseStreamDecoder::line_done(const Sink& sink) {
  if (!discarding_) {
    const PoseParseResult r = parse_pose_line(line_);
    count(r.status);
    if (r.status == PoseParse::Ok) sink(r.sample);
  }
  discarding_ = false;
  line_.clear();
}

void PoseStreamDecoder::feed(std::span<const char> bytes, const Sink& sink) {
  if (format_ == PoseWireFormat::Binary) {
    // Bounded: at most one partial packet stays between calls.
    for (const char c : bytes) {
      packet_.push_back(static_cast<std::uint8_t>(c));
      if (packet_.size() >= pose_packet::kSize) feed_binary(sink);
    }
    feed_binary(sink);
    return;
  }
  for (const char c : bytes) {
    if (c == '\n') {
      line_done(sink);
    } else if (!discarding_) {
      if (line_.size() == max_line_) {
        ++counters_.oversized;
        discarding_ = true;
        line_.clear();
      } else {
        line_.push_back(c);
      }
    }
  }
}

void PoseStreamDecoder::feed_binary(const Sink& sink) {
  using namespace pose_packet;
  for (;;) {
    // Find the magic; bytes before it are noise.
    std::size_t start = 0;
    while (start < packet_.size() && packet_[start] != kMagic[0]) ++start;
    while (start < packet_.size()) {
      const std::size_t n = std::min(kMagic.size(), packet_.size() - start);
      if (std::equal(kMagic.begin(), kMagic.begin() + static_cast<std::ptrdiff_t>(n),
                     packet_.begin() + static_cast<std::ptrdiff_t>(start)))
        break;
      ++start;
    }
    if (start > 0) {
      counters_.skipped_bytes += start;
      packet_.erase(packet_.begin(), packet_.begin() + static_cast<std::ptrdiff_t>(start));
    }
    if (packet_.size() < kSize) return;
    const PoseParseResult r = decode_pose_packet(std::span<const std::uint8_t>(packet_.data(), kSize));
    count(r.status);
    if (r.status == PoseParse::Ok) {
      sink(r.sample);
      packet_.erase(packet_.begin(), packet_.begin() + kSize);
    } else {
      // Not a packet after all (or a damaged one): skip this magic and look again.
      ++counters_.skipped_bytes;
      packet_.erase(packet_.begin());
    }
  }
}

void PoseStreamDecoder::feed_datagram(std::span<const char> bytes, const Sink& sink) {
  feed(bytes, sink);
  if (format_ == PoseWireFormat::Line) {
    if (!line_.empty() || discarding_) line_done(sink);
  } else if (!packet_.empty()) {
    ++counters_.malformed;
    packet_.clear();
  }
}

}  // namespace omniprof
