// SPDX-License-Identifier: BSD-3-Clause
// Live odometry links over loopback. Run only through support/netns_run.sh:
// every socket here lives in the test's own network namespace.
#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/write.hpp>
#include <string>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/odometry/open_odometry.hpp"
#include "omniprof/odometry/pose_wire.hpp"
#include "omniprof/odometry/tcp_pose_client.hpp"
#include "omniprof/odometry/udp_pose_listener.hpp"

using namespace omniprof;
namespace asio = boost::asio;
using asio::ip::tcp;
using asio::ip::udp;
using namespace std::chrono_literals;

namespace {

constexpr std::int64_t kMs = 1'000'000;

PoseSample sample(std::int64_t t, double x) {
  PoseSample s;
  s.timestamp_ns = t;
  s.position = {x, 0, 0};
  return s;
}

// The robot's side of a TCP link: accepts one client at a time.
struct RobotServer {
  asio::io_context io;
  tcp::acceptor acceptor{io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0)};
  std::uint16_t port() const { return acceptor.local_endpoint().port(); }
  tcp::socket accept() {
    tcp::socket s(io);
    acceptor.accept(s);
    return s;
  }
};

void send(tcp::socket& s, const std::string& bytes) { asio::write(s, asio::buffer(bytes)); }

bool wait_samples(OdometrySource& source, std::uint64_t n) {
  return source.wait_until([n](const OdometryHealth& h) { return h.buffer.accepted >= n; }, 10s);
}

}  // namespace

TEST(TcpPoseClient, SurvivesGarbageAndReconnectsAfterThePeerLeaves) {
  RobotServer robot;
  OdometryConfig config;
  config.clock_mode = ClockMode::Host;
  config.backoff_min = 20ms;
  config.backoff_max = 200ms;
  TcpPoseClient client("127.0.0.1", robot.port(), config);
  {
    tcp::socket link = robot.accept();
    const std::string first = format_pose_line(sample(1000, 1));
    send(link, first.substr(0, 7));  // a line split across writes
    send(link,
         first.substr(7) + "#comment\n%%garbage%%\n1,nan,0,0,1,0,0,0\n" + std::string(1000, 'q') + "\n");
    send(link, format_pose_line(sample(1000, 9)));  // duplicate timestamp
    send(link, format_pose_line(sample(500, 9)));   // out of order
    send(link, format_pose_line(sample(2000, 2)));
    ASSERT_TRUE(client.wait_until(
        [](const OdometryHealth& h) { return h.buffer.out_of_order == 1 && h.buffer.accepted == 2; }, 10s));
  }  // the robot drops the connection; the client comes back by itself
  tcp::socket again = robot.accept();
  send(again, format_pose_line(sample(3000, 3)));
  ASSERT_TRUE(wait_samples(client, 3));
  const OdometryHealth h = client.health();
  EXPECT_TRUE(h.connected);
  EXPECT_EQ(h.reconnects, 1u);
  EXPECT_EQ(h.buffer.duplicates, 1u);
  EXPECT_EQ(h.decoder.malformed, 2u);  // the garbage and the NaN
  EXPECT_EQ(h.decoder.oversized, 1u);
  EXPECT_EQ(h.last_error, "peer closed the connection");
  const PoseMatch m = client.match_host_time(1500);
  ASSERT_EQ(m.status, MatchStatus::Matched);
  EXPECT_DOUBLE_EQ(m.pose.translation().x(), 1.5);
}

TEST(TcpPoseClient, UnreachablePeerIsReportedNotFatal) {
  std::uint16_t port = 0;
  {
    RobotServer probe;  // a port that was free a moment ago, now closed
    port = probe.port();
  }
  OdometryConfig config;
  config.backoff_min = 10ms;
  config.backoff_max = 50ms;
  TcpPoseClient client("127.0.0.1", port, config);
  ASSERT_TRUE(client.wait_until([](const OdometryHealth& h) { return !h.last_error.empty(); }, 10s));
  EXPECT_FALSE(client.health().connected);
  EXPECT_NE(client.health().last_error.find("cannot connect"), std::string::npos)
      << client.health().last_error;
}

TEST(TcpPoseClient, BinaryStreamWithClockEstimation) {
  RobotServer robot;
  OdometryConfig config;
  config.format = PoseWireFormat::Binary;
  config.clock.min_samples = 4;
  config.buffer.sync_threshold_ns = 40 * kMs;
  TcpPoseClient client("127.0.0.1", robot.port(), config);
  tcp::socket link = robot.accept();
  // The robot stamps with its own clock, 7 s behind this host's.
  std::vector<std::int64_t> stamps;
  for (int i = 0; i < 20; ++i) {
    stamps.push_back(monotonic_now_ns() - 7'000 * kMs);
    const auto p = encode_pose_packet(sample(stamps.back(), i * 0.01));
    asio::write(link, asio::buffer(p.data(), p.size()));
  }
  ASSERT_TRUE(wait_samples(client, 20));
  const OdometryHealth h = client.health();
  ASSERT_TRUE(h.clock_offset_ns.has_value());
  // recv - sent is 7 s plus the transport delay, which loopback keeps small.
  EXPECT_GE(*h.clock_offset_ns, 7'000 * kMs);
  EXPECT_LT(*h.clock_offset_ns, 7'000 * kMs + 2'000 * kMs);
  // A frame stamped on this host maps onto the robot's time line through the offset.
  const std::int64_t between = stamps[9] + (stamps[10] - stamps[9]) / 2;
  const PoseMatch m = client.match_host_time(between + *h.clock_offset_ns);
  ASSERT_EQ(m.status, MatchStatus::Matched);
  EXPECT_GE(m.pose.translation().x(), 0.09 - 1e-12);
  EXPECT_LE(m.pose.translation().x(), 0.10 + 1e-12);
  EXPECT_EQ(client.match_host_time(stamps.back() + 1'000 * kMs + *h.clock_offset_ns).status,
            MatchStatus::NotYet);
}

TEST(UdpPoseListener, DatagramsLinesAndOversized) {
  OdometryConfig config;
  config.clock_mode = ClockMode::Host;
  config.max_datagram = 512;
  UdpPoseListener listener("", 0, config);
  EXPECT_EQ(listener.describe(), "udp://127.0.0.1:" + std::to_string(listener.local_port()));
  asio::io_context io;
  udp::socket out(io, udp::endpoint(udp::v4(), 0));
  const udp::endpoint to(asio::ip::make_address("127.0.0.1"), listener.local_port());
  out.send_to(asio::buffer(format_pose_line(sample(10, 1)) + format_pose_line(sample(20, 2))), to);
  out.send_to(asio::buffer(std::string(2000, '7')), to);
  out.send_to(asio::buffer(std::string("\x01\x02garbage")), to);
  out.send_to(asio::buffer(format_pose_line(sample(30, 3))), to);
  ASSERT_TRUE(wait_samples(listener, 3));
  ASSERT_TRUE(listener.wait_until(
      [](const OdometryHealth& h) { return h.decoder.oversized == 1 && h.decoder.malformed == 1; }, 10s));
  EXPECT_EQ(listener.match_host_time(25).status, MatchStatus::Matched);
}

TEST(UdpPoseListener, BindsToLoopbackByDefaultAndRefusesABusyPort) {
  UdpPoseListener first("", 0);
  EXPECT_THROW(UdpPoseListener second("127.0.0.1", first.local_port()), DeviceError);
  auto via_uri = open_odometry("udp://:0?format=binary");
  EXPECT_NE(via_uri->describe().find("udp://127.0.0.1:"), std::string::npos);
  EXPECT_THROW(open_odometry("udp://not-an-ip:5000"), ConfigError);
}
