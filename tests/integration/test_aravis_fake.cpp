// SPDX-License-Identifier: BSD-3-Clause
// The Aravis driver against Aravis's GigE Vision fake camera over real GVCP/GVSP on
// 127.0.0.1. Each test case runs in its own network namespace (tests/support/netns_run.sh) with one
// fake camera in it.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "fake_gv_camera.hpp"
#include "omniprof/aravis/aravis_source.hpp"
#include "omniprof/core/errors.hpp"

using namespace omniprof;
using namespace std::chrono_literals;
using omniprof::test::FakeCameraSetup;
using omniprof::test::FakeGvCamera;
using omniprof::test::RingPattern;

namespace {

const std::string kXml = OMNIPROF_TEST_DATA "/omniprof-fake-camera.xml";

AravisConfig base_config() {
  AravisConfig c;
  c.device = omniprof::test::kFakeAddress;
  c.packet_socket = false;  // plain UDP: repeatable, needs no CAP_NET_RAW
  c.width = 320;
  c.height = 240;
  c.frame_rate = 50;
  c.buffer_count = 8;
  return c;
}

Frame next_frame(FrameSource& source, std::chrono::milliseconds within = 3000ms) {
  const auto until = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < until) {
    FetchResult r = source.next(200ms);
    if (r.status == FetchStatus::Frame) return std::move(r.frame);
  }
  ADD_FAILURE() << "no frame within " << within.count() << " ms";
  return {};
}

/// Pixels that differ from the ground truth of frame `frame_id` (ROI at ox, oy; value << shift).
int mismatches(const Frame& f, const RingPattern& p, std::uint64_t frame_id, int ox, int oy) {
  const FrameView& v = f.view();
  const int shift = v.bit_depth - 8;
  int bad = 0;
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) bad += v.at(x, y) != (p.value8(x + ox, y + oy, frame_id) << shift);
  return bad;
}

/// The frame id (mod the pattern period) whose ground truth `f` shows exactly, or -1.
int identify(const Frame& f, const RingPattern& p) {
  for (int k = 0; k < RingPattern::kPeriod; ++k)
    if (mismatches(f, p, static_cast<std::uint64_t>(k), 0, 0) == 0) return k;
  return -1;
}

}  // namespace

TEST(AravisFake, StreamsGroundTruthFramesWithRoiFromARaisedSensor) {
  FakeGvCamera camera({kXml, 2320, 1728});
  AravisConfig c = base_config();
  c.width = 640;
  c.height = 480;
  c.offset_x = 840;
  c.offset_y = 624;
  c.exposure_us = 500;
  c.gain = 6;
  AravisSource source(c);
  EXPECT_EQ(source.applied().width, 640);
  EXPECT_EQ(*source.applied().offset_x, 840);
  EXPECT_DOUBLE_EQ(*source.applied().exposure_us, 500);
  EXPECT_DOUBLE_EQ(*source.applied().gain, 6);
  EXPECT_NEAR(*source.applied().frame_rate, 50, 0.01);
  EXPECT_GT(source.applied().packet_size, 0);
  EXPECT_EQ(camera.read_register(ARV_FAKE_CAMERA_REGISTER_EXPOSURE_TIME_US), 500u);
  EXPECT_EQ(source.sensor().camera.width, 640);
  EXPECT_EQ(source.describe(), "aravis:127.0.0.1");

  source.start();
  std::uint64_t previous = 0;
  std::int64_t previous_device = 0;
  std::uint64_t ok = 0;
  std::uint64_t incomplete = 0;
  for (int i = 0; i < 12; ++i) {
    Frame f = next_frame(source);
    ASSERT_FALSE(f.empty());
    (f.info().status == FrameStatus::Ok ? ok : incomplete) += 1;
    EXPECT_EQ(f.view().width, 640);
    EXPECT_EQ(f.view().format, PixelFormat::Mono8);
    // The index is the fake's frame id, so the frame must show that frame's ring.
    if (f.info().status == FrameStatus::Ok) {
      EXPECT_EQ(mismatches(f, camera.pattern(), f.info().index, 840, 624), 0) << "frame " << f.info().index;
    }
    if (i > 0) {
      EXPECT_EQ(f.info().index, previous + 1);
      EXPECT_GT(f.info().device_timestamp_ns, previous_device);
    }
    const std::int64_t now = monotonic_now_ns();
    EXPECT_LE(f.info().host_timestamp_ns, now);
    EXPECT_GT(f.info().host_timestamp_ns, now - 1'000'000'000);
    previous = f.info().index;
    previous_device = f.info().device_timestamp_ns;
  }
  const SourceCounters n = source.counters();
  // Loopback under load may lose the odd packet; whatever happens is counted exactly.
  EXPECT_GE(ok, 10u);
  EXPECT_EQ(n.completed, ok);
  EXPECT_EQ(n.incomplete, incomplete);
  EXPECT_EQ(n.dropped, 0u);
  EXPECT_EQ(n.missing_packets > 0, incomplete > 0);
}

TEST(AravisFake, FullRaisedSensorArrives) {
  FakeGvCamera camera({kXml, 2320, 1728});
  AravisConfig c = base_config();
  c.width = 2320;
  c.height = 1728;
  c.frame_rate = 10;
  c.packet_size = test::kLoopbackPacketSize;
  AravisSource source(c);
  EXPECT_EQ(source.applied().packet_size, test::kLoopbackPacketSize);
  source.start();
  // 70 packets a frame over a loaded loopback: the odd frame may lose some (counted, never hidden).
  Frame f;
  for (int i = 0; i < 20 && (f.empty() || f.info().status != FrameStatus::Ok); ++i) f = next_frame(source);
  ASSERT_FALSE(f.empty());
  ASSERT_EQ(f.info().status, FrameStatus::Ok);
  EXPECT_EQ(f.view().width, 2320);
  EXPECT_EQ(f.view().height, 1728);
  EXPECT_EQ(mismatches(f, camera.pattern(), f.info().index, 0, 0), 0);
  EXPECT_GE(source.counters().completed, 1u);
}

class AravisFakeFormats : public ::testing::TestWithParam<std::pair<std::string, int>> {};

TEST_P(AravisFakeFormats, DeepFormatsArriveAsMono16WithTheirBitDepth) {
  FakeGvCamera camera({kXml, 640, 480});
  AravisConfig c = base_config();
  c.pixel_format = GetParam().first;
  AravisSource source(c);
  EXPECT_EQ(source.applied().pixel_format, GetParam().first);
  source.start();
  for (int i = 0; i < 3; ++i) {
    Frame f = next_frame(source);
    ASSERT_FALSE(f.empty());
    EXPECT_EQ(f.view().format, PixelFormat::Mono16);
    EXPECT_EQ(f.view().bit_depth, GetParam().second);
    if (f.info().status == FrameStatus::Ok) {
      EXPECT_EQ(mismatches(f, camera.pattern(), f.info().index, 0, 0), 0) << GetParam().first;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Formats, AravisFakeFormats,
    ::testing::Values(std::pair{std::string("Mono10"), 10}, std::pair{std::string("Mono12"), 12},
                      std::pair{std::string("Mono16"), 16}, std::pair{std::string("Mono10Packed"), 10},
                      std::pair{std::string("Mono12Packed"), 12}, std::pair{std::string("Mono10p"), 10},
                      std::pair{std::string("Mono12p"), 12}),
    [](const auto& info) { return info.param.first; });

TEST(AravisFake, SoftwareTriggerFiresAtTheRequestedRate) {
  FakeCameraSetup setup{kXml, 640, 480};
  setup.trigger_frequency = 500;  // the fake polls its trigger register this often
  FakeGvCamera camera(setup);
  AravisConfig c = base_config();
  c.trigger = TriggerMode::Software;
  c.frame_rate = 40;
  AravisSource source(c);
  EXPECT_EQ(source.applied().trigger_source, "Software");
  EXPECT_EQ(camera.read_register(ARV_FAKE_CAMERA_REGISTER_TRIGGER_MODE), 1u);
  EXPECT_EQ(camera.read_register(ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOURCE), 1u);
  source.start();
  constexpr int kFrames = 9;
  std::int64_t first_ns = 0;
  std::int64_t last_ns = 0;
  for (int i = 0; i < kFrames; ++i) {
    Frame f = next_frame(source);
    ASSERT_FALSE(f.empty());
    if (f.info().status == FrameStatus::Ok)
      EXPECT_EQ(mismatches(f, camera.pattern(), f.info().index, 0, 0), 0);
    (i == 0 ? first_ns : last_ns) = f.info().host_timestamp_ns;
  }
  EXPECT_EQ(source.counters().completed + source.counters().incomplete, static_cast<std::uint64_t>(kFrames));
  // One trigger per 25 ms and never a burst: the frames cannot come faster than 40 a second.
  // Arrival times carry delivery jitter, and a late first frame shortens the span by up to a
  // period (plus 10 ms for the fake's 2 ms trigger polling); a burst would shorten it by many.
  // A loaded host may make them slower, but not by much more than the period itself.
  const double span_ms = static_cast<double>(last_ns - first_ns) / 1e6;
  const double period_ms = 1e3 / *c.frame_rate;
  EXPECT_GE(span_ms, (kFrames - 2) * period_ms - 10) << "frames came faster than the requested rate";
  EXPECT_LE(span_ms, (kFrames - 1) * period_ms * 3 + 200) << "frames came far slower than the requested rate";
}

// The fake camera has no trigger input; what can be checked is that the encoder line, its
// edge and the laser strobe output reach the camera's registers, and that nothing free-runs.
TEST(AravisFake, HardwareTriggerAndStrobeAreConfigured) {
  FakeGvCamera camera({kXml, 640, 480});
  AravisConfig c = base_config();
  c.trigger = TriggerMode::Hardware;
  c.trigger_source = "Line1";
  c.trigger_activation = "FallingEdge";
  c.strobe_line = "Line2";
  AravisSource source(c);
  EXPECT_EQ(source.applied().trigger_source, "Line1");
  EXPECT_EQ(source.applied().trigger_activation, "FallingEdge");
  EXPECT_EQ(camera.read_register(ARV_FAKE_CAMERA_REGISTER_TRIGGER_MODE), 1u);
  EXPECT_EQ(camera.read_register(ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOURCE), 2u);      // Line1
  EXPECT_EQ(camera.read_register(ARV_FAKE_CAMERA_REGISTER_TRIGGER_ACTIVATION), 1u);  // FallingEdge
  EXPECT_EQ(camera.read_register(0x400 + 2 * 4), 1u);  // LineMode[Line2] = Output
  EXPECT_EQ(camera.read_register(0x420 + 2 * 4), 1u);  // LineSource = ExposureActive
  source.start();
  EXPECT_EQ(source.next(500ms).status, FetchStatus::Timeout);
}

TEST(AravisFake, RefusedFeaturesAreConfigErrorsNamingTheFeature) {
  FakeGvCamera camera({"", 640, 480});  // the fake camera's own, much smaller feature set
  auto key_of = [](AravisConfig c) -> std::string {
    try {
      AravisSource source(std::move(c));
    } catch (const ConfigError& e) {
      return e.key();
    }
    return "accepted";
  };
  AravisConfig strobe = base_config();
  strobe.strobe_line = "Line2";
  EXPECT_EQ(key_of(strobe), "LineSelector");
  AravisConfig packed = base_config();
  packed.pixel_format = "Mono12Packed";
  EXPECT_EQ(key_of(packed), "PixelFormat");
  AravisConfig wide = base_config();
  wide.width = 5000;
  EXPECT_EQ(key_of(wide), "Width");
  AravisConfig line1 = base_config();
  line1.trigger = TriggerMode::Hardware;  // the fake's only input is Line0
  EXPECT_EQ(key_of(line1), "TriggerSource");
  AravisConfig slow = base_config();
  slow.exposure_us = 5e7;
  EXPECT_EQ(key_of(slow), "ExposureTimeAbs");
  // Legacy names stand in for the SFNC ones where the camera only has those.
  AravisConfig legacy = base_config();
  legacy.exposure_us = 2000;
  legacy.gain = 3;
  EXPECT_EQ(key_of(legacy), "accepted");
}

TEST(AravisFake, UnknownDeviceIsADeviceError) {
  AravisConfig c = base_config();
  c.device = "127.0.0.2";
  EXPECT_THROW(AravisSource{c}, DeviceError);
}

TEST(AravisFake, OpensThroughTheUriRegistry) {
  FakeGvCamera camera({kXml, 640, 480});
  register_aravis_source();
  auto source = open_source("aravis:127.0.0.1?packet_socket=false&width=160&height=120&pixel_format=Mono12p");
  EXPECT_EQ(source->describe(), "aravis:127.0.0.1");
  source->start();
  Frame f = next_frame(*source);
  ASSERT_FALSE(f.empty());
  EXPECT_EQ(f.view().width, 160);
  EXPECT_EQ(f.view().bit_depth, 12);
  EXPECT_THROW(open_source("aravis:127.0.0.1?exposure=3"), ConfigError);
}

TEST(AravisFake, PacketLossGivesIncompleteFramesCountedNeverHidden) {
  FakeCameraSetup setup{kXml, 640, 480};
  setup.lost_ratio = 0.02;
  FakeGvCamera camera(setup);
  AravisConfig c = base_config();
  c.width = 640;
  c.height = 480;
  c.packet_size = 1400;  // ~220 packets a frame: nearly every frame loses some
  c.packet_resend = false;
  AravisSource source(c);
  source.start();
  int ok = 0;
  int incomplete = 0;
  for (int i = 0; i < 15; ++i) {
    Frame f = next_frame(source);
    ASSERT_FALSE(f.empty());
    if (f.info().status == FrameStatus::Ok) {
      ++ok;
      // Whole and uncorrupted. (Not checked against the index: under loss Aravis may report
      // a frame id of 0, and the index then counts frames instead.)
      EXPECT_GE(identify(f, camera.pattern()), 0);
    } else {
      ++incomplete;
    }
  }
  const SourceCounters n = source.counters();
  EXPECT_GT(incomplete, 0);
  EXPECT_EQ(n.incomplete, static_cast<std::uint64_t>(incomplete));
  EXPECT_EQ(n.completed, static_cast<std::uint64_t>(ok));
  EXPECT_GT(n.missing_packets, 0u);

  // Loss stops: frames are whole again.
  camera.set_lost_ratio(0.0);
  source.next(200ms);
  int whole = 0;
  for (int i = 0; i < 10; ++i) {
    Frame f = next_frame(source);
    if (f.info().status != FrameStatus::Ok) continue;
    ++whole;
    EXPECT_GE(identify(f, camera.pattern()), 0);
  }
  EXPECT_GE(whole, 1);
}

TEST(AravisFake, CameraLostMidCaptureReconnectsWithTheSameSettings) {
  FakeGvCamera camera({kXml, 640, 480});
  AravisConfig c = base_config();
  c.pixel_format = "Mono12Packed";
  c.exposure_us = 700;
  c.reconnect_min = 200ms;
  c.reconnect_max = 800ms;
  c.buffer_count = 16;  // the test holds the frames from before the loss
  AravisSource source(c);
  source.start();

  std::vector<Frame> before;
  for (int i = 0; i < 6; ++i) before.push_back(next_frame(source));
  source.drive_output_line({"Line2", "ExposureActive", "", false});

  camera.stop();
  bool lost = false;
  for (auto until = std::chrono::steady_clock::now() + 15s;
       std::chrono::steady_clock::now() < until && !lost;) {
    FetchResult r = source.next(200ms);
    lost = r.status == FetchStatus::Lost;
    if (r.status == FetchStatus::Frame) before.push_back(std::move(r.frame));  // still in flight at the stop
  }
  const std::uint64_t last = before.back().info().index;
  ASSERT_TRUE(lost) << "the loss of the camera was never reported";
  // A few attempts fail while it is away; then it comes back with power-on defaults.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(source.next(300ms).status, FetchStatus::Lost);
  // A line driven while the camera is away takes effect when it is back.
  EXPECT_THROW(source.drive_output_line({"Line2", "UserOutput1", "UserOutput1", true}), DeviceLostError);
  camera.start();
  EXPECT_EQ(camera.read_register(ARV_FAKE_CAMERA_REGISTER_WIDTH), 512u);

  Frame after;
  for (auto until = std::chrono::steady_clock::now() + 20s;
       std::chrono::steady_clock::now() < until && after.empty();) {
    FetchResult r = source.next(200ms);
    if (r.status == FetchStatus::Frame) after = std::move(r.frame);
  }
  ASSERT_FALSE(after.empty()) << "capture did not resume";
  // Same settings as before the loss, reapplied to the fresh camera.
  EXPECT_EQ(after.view().width, 320);
  EXPECT_EQ(after.view().bit_depth, 12);
  EXPECT_EQ(camera.read_register(ARV_FAKE_CAMERA_REGISTER_EXPOSURE_TIME_US), 700u);
  EXPECT_EQ(camera.read_register(0x420 + 2 * 4), 3u);  // LineSource[Line2] = UserOutput1
  EXPECT_EQ(camera.read_register(0x440 + 1 * 4), 1u);  // UserOutputValue[UserOutput1]
  EXPECT_EQ(after.info().index, last + 1);
  Frame again = next_frame(source);
  EXPECT_EQ(again.info().index, last + 2);

  const auto gaps = source.gaps();
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].last_index, last);
  EXPECT_EQ(gaps[0].next_index, last + 1);
  EXPECT_GT(gaps[0].resumed_host_ns, gaps[0].lost_host_ns);
  EXPECT_LE(gaps[0].lost_host_ns, after.info().host_timestamp_ns);
  const SourceCounters n = source.counters();
  EXPECT_EQ(n.reconnects, 1u);
  EXPECT_EQ(n.dropped, 0u);

  // Frames delivered before the loss are intact.
  for (std::size_t i = 0; i < before.size(); ++i) {
    ASSERT_FALSE(before[i].empty());
    if (before[i].info().status == FrameStatus::Ok) {
      EXPECT_EQ(mismatches(before[i], camera.pattern(), before[i].info().index, 0, 0), 0);
    }
    if (i > 0) EXPECT_EQ(before[i].info().index, before[i - 1].info().index + 1);
  }
  // And frames after it show ground truth again (the fresh camera counts ids from 1).
  if (after.info().status == FrameStatus::Ok) EXPECT_GE(identify(after, camera.pattern()), 0);
}
