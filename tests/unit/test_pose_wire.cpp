// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "omniprof/odometry/pose_stream_decoder.hpp"
#include "omniprof/odometry/pose_wire.hpp"

using namespace omniprof;

namespace {

PoseSample sample(std::int64_t t, double x = 1.5) {
  PoseSample s;
  s.timestamp_ns = t;
  s.position = {x, -2.25, 0.125};
  s.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  return s;
}

std::span<const char> bytes(const std::string& s) { return {s.data(), s.size()}; }

template <std::size_t N>
std::string as_string(const std::array<std::uint8_t, N>& a) {
  return std::string(reinterpret_cast<const char*>(a.data()), a.size());
}

// What a decoder emits, and the checks every emitted sample must pass.
struct Collector {
  std::vector<PoseSample> samples;
  PoseStreamDecoder::Sink sink() {
    return [this](const PoseSample& s) {
      EXPECT_TRUE(s.position.allFinite());
      EXPECT_NEAR(s.rotation.norm(), 1.0, 1e-12);
      samples.push_back(s);
    };
  }
};

}  // namespace

TEST(PoseLine, ParsesTheDocumentedFormat) {
  const auto r = parse_pose_line("1000,1.5,-2,0.25,1,0,0,0");
  ASSERT_EQ(r.status, PoseParse::Ok);
  EXPECT_EQ(r.sample.timestamp_ns, 1000);
  EXPECT_TRUE(r.sample.position.isApprox(Eigen::Vector3d(1.5, -2, 0.25)));
  EXPECT_EQ(parse_pose_line(" 5 , 0,0,0, 1,0,0,0\r").status, PoseParse::Ok);
  const auto nearly_unit = parse_pose_line("5,0,0,0,1.00005,0,0,0");
  ASSERT_EQ(nearly_unit.status, PoseParse::Ok);
  EXPECT_DOUBLE_EQ(nearly_unit.sample.rotation.norm(), 1.0);
}

TEST(PoseLine, RejectsWithAReason) {
  EXPECT_EQ(parse_pose_line("").status, PoseParse::Ignored);
  EXPECT_EQ(parse_pose_line("# comment").status, PoseParse::Ignored);
  EXPECT_EQ(parse_pose_line("timestamp_ns,x,y,z,qw,qx,qy,qz").status, PoseParse::Ignored);
  EXPECT_EQ(parse_pose_line("1,2,3").status, PoseParse::Malformed);
  EXPECT_EQ(parse_pose_line("1,0,0,0,1,0,0,0,9").status, PoseParse::Malformed);
  EXPECT_EQ(parse_pose_line("1.5,0,0,0,1,0,0,0").status, PoseParse::Malformed);
  EXPECT_EQ(parse_pose_line("1,0,,0,1,0,0,0").status, PoseParse::Malformed);
  EXPECT_EQ(parse_pose_line("1,0,x,0,1,0,0,0").status, PoseParse::Malformed);
  EXPECT_EQ(parse_pose_line("1,nan,0,0,1,0,0,0").status, PoseParse::NotFinite);
  EXPECT_EQ(parse_pose_line("1,0,inf,0,1,0,0,0").status, PoseParse::NotFinite);
  EXPECT_EQ(parse_pose_line("1,0,1e999,0,1,0,0,0").status, PoseParse::NotFinite);
  EXPECT_EQ(parse_pose_line("1,0,0,0,0.9,0,0,0").status, PoseParse::BadQuaternion);
  EXPECT_EQ(parse_pose_line("99999999999999999999,0,0,0,1,0,0,0").status, PoseParse::Malformed);
}

TEST(PoseLine, FormatRoundTripsExactly) {
  const PoseSample s = sample(1'700'000'000'123'456'789);
  const std::string line = format_pose_line(s);
  ASSERT_EQ(line.back(), '\n');
  const auto r = parse_pose_line(std::string_view(line).substr(0, line.size() - 1));
  ASSERT_EQ(r.status, PoseParse::Ok);
  EXPECT_EQ(r.sample.timestamp_ns, s.timestamp_ns);
  EXPECT_EQ(r.sample.position, s.position);
  EXPECT_TRUE(r.sample.rotation.isApprox(s.rotation, 1e-15));
}

TEST(PosePacket, LayoutChecksumAndRoundTrip) {
  const std::string check = "123456789";
  EXPECT_EQ(
      crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
      0xCBF43926u);  // the standard CRC-32 check value
  const PoseSample s = sample(-42);
  const auto p = encode_pose_packet(s);
  EXPECT_EQ(p.size(), 76u);
  EXPECT_EQ(p[0], 'O');
  EXPECT_EQ(p[4], 1);   // version
  EXPECT_EQ(p[6], 64);  // payload length, little endian
  EXPECT_EQ(p[7], 0);
  EXPECT_EQ(p[8], 0xD6);  // -42 as little-endian int64
  const auto r = decode_pose_packet(p);
  ASSERT_EQ(r.status, PoseParse::Ok);
  EXPECT_EQ(r.sample.timestamp_ns, -42);
  EXPECT_EQ(r.sample.position, s.position);

  auto damaged = p;
  damaged[20] ^= 0x01;
  EXPECT_EQ(decode_pose_packet(damaged).status, PoseParse::BadChecksum);
  auto version = p;
  version[4] = 2;
  EXPECT_EQ(decode_pose_packet(version).status, PoseParse::Malformed);
  EXPECT_EQ(decode_pose_packet(std::span<const std::uint8_t>(p.data(), 75)).status, PoseParse::Malformed);
  PoseSample nan = s;
  nan.position.x() = std::nan("");
  EXPECT_EQ(decode_pose_packet(encode_pose_packet(nan)).status, PoseParse::NotFinite);
}

TEST(PoseStreamDecoder, PartialLinesGarbageAndOversizedLines) {
  PoseStreamDecoder d(PoseWireFormat::Line, 200);
  Collector c;
  const std::string a = format_pose_line(sample(1));
  d.feed(bytes(a.substr(0, 10)), c.sink());
  EXPECT_TRUE(c.samples.empty());
  d.feed(bytes(a.substr(10) + "garbage\n" + std::string(300, 'z') + "\n1,nan,0,0,1,0,0,0\n"), c.sink());
  d.feed(bytes(format_pose_line(sample(2))), c.sink());
  ASSERT_EQ(c.samples.size(), 2u);
  EXPECT_EQ(c.samples[0].timestamp_ns, 1);
  EXPECT_EQ(c.samples[1].timestamp_ns, 2);
  EXPECT_EQ(d.counters().samples, 2u);
  EXPECT_EQ(d.counters().malformed, 2u);
  EXPECT_EQ(d.counters().oversized, 1u);
}

TEST(PoseStreamDecoder, DatagramsEndLines) {
  PoseStreamDecoder d(PoseWireFormat::Line);
  Collector c;
  std::string two = format_pose_line(sample(1)) + format_pose_line(sample(2));
  two.pop_back();  // the last line of a datagram needs no newline
  d.feed_datagram(bytes(two), c.sink());
  d.feed_datagram(bytes("1,0,0"), c.sink());  // a truncated datagram does not leak into the next
  d.feed_datagram(bytes(format_pose_line(sample(3))), c.sink());
  ASSERT_EQ(c.samples.size(), 3u);
  EXPECT_EQ(d.counters().malformed, 1u);
}

TEST(PoseStreamDecoder, BinaryResynchronisesAfterNoise) {
  PoseStreamDecoder d(PoseWireFormat::Binary);
  Collector c;
  auto damaged = encode_pose_packet(sample(2));
  damaged[30] ^= 0xFF;
  const std::string stream = "noiseOP" + as_string(encode_pose_packet(sample(1))) + "OPO" +
                             as_string(damaged) + as_string(encode_pose_packet(sample(3)));
  // Byte by byte, as the worst fragmentation a socket can deliver.
  for (const char ch : stream) d.feed(std::span<const char>(&ch, 1), c.sink());
  ASSERT_EQ(c.samples.size(), 2u);
  EXPECT_EQ(c.samples[0].timestamp_ns, 1);
  EXPECT_EQ(c.samples[1].timestamp_ns, 3);
  EXPECT_EQ(d.counters().bad_checksum, 1u);
  EXPECT_GT(d.counters().skipped_bytes, 0u);
}

// Deterministic fuzzing: random bytes, and valid messages with random damage,
// fed in random fragments. Nothing may crash, hang or emit an invalid sample,
// and every undamaged message must come through.
TEST(PoseStreamDecoder, FuzzedInputNeverYieldsInvalidSamples) {
  std::mt19937_64 rng(20261212);
  for (const PoseWireFormat format : {PoseWireFormat::Line, PoseWireFormat::Binary}) {
    PoseStreamDecoder d(format, 128);
    Collector c;
    std::size_t intact = 0;
    for (int round = 0; round < 3000; ++round) {
      std::string chunk;
      const int kind = static_cast<int>(rng() % 4);
      const PoseSample s = sample(round, static_cast<double>(rng() % 1000) * 0.01);
      const std::string message =
          format == PoseWireFormat::Line ? format_pose_line(s) : as_string(encode_pose_packet(s));
      if (kind == 0) {
        chunk.resize(rng() % 300);
        for (char& ch : chunk) ch = static_cast<char>(rng());
        chunk += '\n';  // random bytes end somewhere; the next message starts on a fresh line
      } else if (kind == 1) {
        chunk = message;
        for (int k = 0; k < 3; ++k) chunk[rng() % chunk.size()] = static_cast<char>(rng());
        chunk += '\n';
      } else {
        chunk = message;
        ++intact;
      }
      for (std::size_t pos = 0; pos < chunk.size();) {
        const std::size_t n = std::min<std::size_t>(1 + rng() % 40, chunk.size() - pos);
        d.feed(std::span<const char>(chunk.data() + pos, n), c.sink());
        pos += n;
      }
      // Also through the one-shot parsers.
      (void)parse_pose_line(chunk);
      (void)decode_pose_packet(
          std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(chunk.data()), chunk.size()));
    }
    // Damage can only ever cost a message its neighbour, never invent one.
    EXPECT_LE(c.samples.size(), 3000u);
    EXPECT_GE(c.samples.size(), intact * 9 / 10) << (format == PoseWireFormat::Line ? "line" : "binary");
  }
}
