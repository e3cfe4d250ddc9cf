// SPDX-License-Identifier: BSD-3-Clause
// Odometry sources that need no network: the serial encoder on a
// pseudo-terminal, odometry.csv, and the URI forms.
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <thread>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/odometry/open_odometry.hpp"
#include "omniprof/odometry/serial_encoder_source.hpp"

using namespace omniprof;
using namespace std::chrono_literals;

namespace {

/// A raw pseudo-terminal pair: the encoder counter's end is `master`.
struct Pty {
  int master = -1;
  int slave = -1;
  std::string name;
};

Pty open_pty() {
  termios raw{};
  cfmakeraw(&raw);
  Pty p;
  std::array<char, 128> name{};
  if (::openpty(&p.master, &p.slave, name.data(), &raw, nullptr) != 0) return {};
  p.name = name.data();
  return p;
}

/// An encoder counter on the pty's slave end, stamping on the host's clock.
SerialEncoderConfig encoder_on(const Pty& pty, double mm_per_tick) {
  SerialEncoderConfig encoder;
  encoder.line.path = pty.name;
  encoder.mm_per_tick = mm_per_tick;
  return encoder;
}

}  // namespace

TEST(EncoderLine, Parses) {
  EXPECT_EQ(parse_encoder_line("1234")->ticks, 1234);
  EXPECT_FALSE(parse_encoder_line("1234")->timestamp_ns.has_value());
  const auto stamped = parse_encoder_line("99, -5");
  ASSERT_TRUE(stamped.has_value());
  EXPECT_EQ(*stamped->timestamp_ns, 99);
  EXPECT_EQ(stamped->ticks, -5);
  EXPECT_FALSE(parse_encoder_line("").has_value());
  EXPECT_FALSE(parse_encoder_line("12a").has_value());
  EXPECT_FALSE(parse_encoder_line("1,2,3").has_value());
  EXPECT_FALSE(parse_encoder_line("1.5").has_value());
}

TEST(SerialEncoderSource, TicksBecomeDistanceAlongTheTrack) {
  const Pty pty = open_pty();
  ASSERT_GE(pty.master, 0);
  const int master = pty.master;
  SerialEncoderConfig encoder = encoder_on(pty, 0.5);
  encoder.axis = -Eigen::Vector3d::UnitY();
  OdometryConfig config;
  config.clock_mode = ClockMode::Host;
  SerialEncoderSource source(encoder, config);
  const std::string lines = "1000,0\n2000,400\nbogus\n3000,800\n";
  ASSERT_EQ(::write(master, lines.data(), lines.size()), static_cast<ssize_t>(lines.size()));
  ASSERT_TRUE(source.wait_until(
      [](const OdometryHealth& h) { return h.buffer.accepted == 3 && h.decoder.malformed == 1; }, 10s));
  EXPECT_EQ(*source.latest_ticks(), 800);
  const PoseMatch m = source.match_host_time(2500);
  ASSERT_EQ(m.status, MatchStatus::Matched);
  EXPECT_TRUE(m.pose.translation().isApprox(Eigen::Vector3d(0, -0.3, 0)));  // 600 ticks * 0.5 mm
  EXPECT_NEAR(source.ticks_at(m.pose.translation()), 600.0, 1e-9);          // the frame's encoder count
  ::close(master);                                                          // the counter is unplugged
  ASSERT_TRUE(
      source.wait_until([](const OdometryHealth& h) { return !h.connected && !h.last_error.empty(); }, 10s));
  ::close(pty.slave);
}

// A frame newer than the newest sample waits (bounded) for the sample after it, which is
// usually still in flight, and is counted once, however long it waited.
TEST(SerialEncoderSource, MatchingWaitsForTheSampleAfterTheFrame) {
  const Pty pty = open_pty();
  ASSERT_GE(pty.master, 0);
  OdometryConfig config;
  config.clock_mode = ClockMode::Host;
  config.buffer.sync_threshold_ns = 2000;
  SerialEncoderSource source(encoder_on(pty, 1.0), config);
  const int master = pty.master;
  const std::string first = "1000,0\n2000,100\n";
  ASSERT_EQ(::write(master, first.data(), first.size()), static_cast<ssize_t>(first.size()));
  ASSERT_TRUE(source.wait_until([](const OdometryHealth& h) { return h.buffer.accepted == 2; }, 10s));
  EXPECT_EQ(source.match_host_time(2500).status, MatchStatus::NotYet);
  std::thread late([&] {
    std::this_thread::sleep_for(100ms);
    const std::string next = "3000,200\n";
    EXPECT_EQ(::write(master, next.data(), next.size()), static_cast<ssize_t>(next.size()));
  });
  const PoseMatch m = source.match_host_time(2500, 10s);
  late.join();
  ASSERT_EQ(m.status, MatchStatus::Matched);
  EXPECT_NEAR(m.pose.translation().x(), 0.15, 1e-12);
  EXPECT_EQ(source.match_host_time(9000, 20ms).status, MatchStatus::NotYet);  // nothing more comes
  const PoseBufferCounters c = source.health().buffer;
  EXPECT_EQ(c.matched, 1u);
  EXPECT_EQ(c.unmatched, 2u);
  ::close(master);
  ::close(pty.slave);
}

TEST(SerialEncoderSource, NeedsACalibration) {
  SerialEncoderConfig encoder;
  encoder.line.path = "/dev/null";
  EXPECT_THROW(SerialEncoderSource source(encoder), ConfigError);
  EXPECT_THROW(open_odometry("serial:/dev/ttyS99?mm_per_tick=0"), ConfigError);
  EXPECT_THROW(open_odometry("serial:/dev/ttyS99?mm_per_tick=1&axis=w"), ConfigError);
}

TEST(CsvOdometrySource, ServesTheFile) {
  const auto path =
      std::filesystem::temp_directory_path() / ("odometry_source_" + std::to_string(::getpid()) + ".csv");
  std::vector<PoseSample> samples(3);
  for (int i = 0; i < 3; ++i) {
    samples[i].timestamp_ns = i * 10'000'000;
    samples[i].position.x() = i;
  }
  write_odometry_csv(path, samples);
  auto source = open_odometry("csv:" + path.string() + "?sync_ms=4");
  EXPECT_EQ(source->health().buffer.accepted, 3u);
  EXPECT_TRUE(source->health().connected);
  const PoseMatch on_sample = source->match_host_time(10'000'000);
  ASSERT_EQ(on_sample.status, MatchStatus::Matched);
  EXPECT_DOUBLE_EQ(on_sample.pose.translation().x(), 1.0);
  EXPECT_EQ(source->match_host_time(5'000'000).status, MatchStatus::Unsynchronised);  // 5 ms > T_s = 4 ms
  EXPECT_EQ(source->match_host_time(25'000'000).status, MatchStatus::NotYet);
  std::filesystem::remove(path);
  EXPECT_THROW(open_odometry("csv:" + path.string()), IoError);
}

TEST(OpenOdometry, RejectsBadUris) {
  EXPECT_THROW(open_odometry("tcp://127.0.0.1"), ConfigError);
  EXPECT_THROW(open_odometry("tcp://:5000"), ConfigError);
  EXPECT_THROW(open_odometry("tcp://127.0.0.1:99999"), ConfigError);
  EXPECT_THROW(open_odometry("tcp://127.0.0.1:5000?format=xml"), ConfigError);
  EXPECT_THROW(open_odometry("tcp://127.0.0.1:5000?clock=sundial"), ConfigError);
  EXPECT_THROW(open_odometry("tcp://127.0.0.1:5000?sync_ms=soon"), ConfigError);
  EXPECT_THROW(open_odometry("carrier-pigeon:coop"), ConfigError);
  EXPECT_THROW(open_odometry("odometry"), ConfigError);
  EXPECT_THROW(open_odometry("serial:/dev/ttyS99?mm_per_tick=1&baud=-9600"), ConfigError);
}

TEST(OpenOdometry, UnknownOptionIsNamedWithTheNearestKnownOne) {
  try {
    open_odometry("tcp://127.0.0.1:5000?sync_msec=4");
    FAIL() << "an unknown option opened";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("odometry.sync_msec"), std::string::npos) << message;
    EXPECT_NE(message.find("did you mean 'odometry.sync_ms'"), std::string::npos) << message;
  }
  // An option of another scheme is unknown here too.
  EXPECT_THROW(open_odometry("tcp://127.0.0.1:5000?baud=9600"), ConfigError);
}
