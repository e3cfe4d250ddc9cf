// SPDX-License-Identifier: BSD-3-Clause
// CameraLineLaser (camera-line:) against Aravis's GigE Vision fake camera on 127.0.0.1, in a
// network namespace of its own (tests/support/netns_run.sh). The fake has no electrical
// lines; what is checked is the register each GenICam feature lands in.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "fake_gv_camera.hpp"
#include "omniprof/aravis/camera_line_laser.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/laser/open_laser.hpp"

using namespace omniprof;
using namespace std::chrono_literals;
using omniprof::test::FakeGvCamera;

namespace {

const std::string kXml = OMNIPROF_TEST_DATA "/omniprof-fake-camera.xml";

// Register map of tests/data/omniprof-fake-camera.xml (4 bytes per selector value).
constexpr std::uint32_t kLineMode = 0x400;
constexpr std::uint32_t kLineSource = 0x420;
constexpr std::uint32_t kUserOutputValue = 0x440;
constexpr std::uint32_t kLine2 = 2 * 4;
constexpr std::uint32_t kSourceOff = 0;
constexpr std::uint32_t kSourceExposureActive = 1;
constexpr std::uint32_t kSourceUserOutput1 = 3;

AravisConfig base_config() {
  AravisConfig c;
  c.device = omniprof::test::kFakeAddress;
  c.packet_socket = false;
  c.width = 160;
  c.height = 120;
  c.frame_rate = 50;
  c.buffer_count = 8;
  return c;
}

std::unique_ptr<LaserController> open_line(const std::string& uri, AravisSource& camera) {
  register_camera_line_laser();
  return open_laser(uri, LaserContext{&camera});
}

}  // namespace

TEST(CameraLineLaser, StrobeDrivesExposureActiveWhileOnAndOffOtherwise) {
  FakeGvCamera camera({kXml, 640, 480});
  AravisSource source(base_config());
  auto laser = open_line("camera-line:Line2", source);
  EXPECT_EQ(camera.read_register(kLineMode + kLine2), 1u);  // Output
  EXPECT_EQ(camera.read_register(kLineSource + kLine2), kSourceOff);
  EXPECT_FALSE(laser->status().emission);

  laser->set_emission(true);
  EXPECT_EQ(camera.read_register(kLineSource + kLine2), kSourceExposureActive);
  EXPECT_TRUE(laser->status().emission);
  laser->set_emission(false);
  EXPECT_EQ(camera.read_register(kLineSource + kLine2), kSourceOff);
  EXPECT_FALSE(laser->status().emission);

  EXPECT_EQ(laser->describe(), "camera-line:Line2 (strobe) on aravis:127.0.0.1");
  EXPECT_NE(laser->identity().model.find("Line2"), std::string::npos);
  EXPECT_THROW(laser->set_power_mw(10), DeviceError);
}

TEST(CameraLineLaser, LevelModeDrivesAUserOutput) {
  FakeGvCamera camera({kXml, 640, 480});
  AravisSource source(base_config());
  auto laser = open_line("camera-line:Line2?mode=level&user_output=UserOutput1", source);
  EXPECT_EQ(camera.read_register(kLineSource + kLine2), kSourceUserOutput1);
  EXPECT_EQ(camera.read_register(kUserOutputValue + 1 * 4), 0u);
  laser->set_emission(true);
  EXPECT_EQ(camera.read_register(kUserOutputValue + 1 * 4), 1u);
  EXPECT_EQ(camera.read_register(kUserOutputValue + 0 * 4), 0u);  // the other user output untouched
  EXPECT_TRUE(laser->status().emission);
  EXPECT_TRUE(laser->switch_off());
  EXPECT_EQ(camera.read_register(kUserOutputValue + 1 * 4), 0u);
  EXPECT_FALSE(laser->status().emission);
}

TEST(CameraLineLaser, DestroyingTheLaserSwitchesTheLineOff) {
  FakeGvCamera camera({kXml, 640, 480});
  AravisSource source(base_config());
  {
    auto laser = open_line("camera-line:Line2", source);
    laser->set_emission(true);
    ASSERT_EQ(camera.read_register(kLineSource + kLine2), kSourceExposureActive);
  }
  EXPECT_EQ(camera.read_register(kLineSource + kLine2), kSourceOff);
}

TEST(CameraLineLaser, RefusalsAreConfigErrorsNamingTheProblem) {
  auto key_of = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const ConfigError& e) {
      return e.key();
    }
    return "accepted";
  };
  {
    FakeGvCamera camera({kXml, 640, 480});
    AravisSource source(base_config());
    EXPECT_EQ(key_of([&] { open_line("camera-line:Line7", source); }), "LineSelector");
    EXPECT_EQ(key_of([&] { open_line("camera-line:Line2?mode=pulse", source); }), "laser.mode");
    EXPECT_EQ(key_of([&] { open_line("camera-line:Line2?speed=3", source); }), "laser.speed");
    EXPECT_EQ(key_of([&] { open_line("camera-line:Line2?mode=level&user_output=UserOutput5", source); }),
              "LineSource");
    register_camera_line_laser();
    EXPECT_EQ(key_of([&] { open_laser("camera-line:Line2"); }), "laser");  // no camera in the context
  }
  FakeGvCamera plain({"", 640, 480});  // the fake's own description has no digital IO features
  AravisSource source(base_config());
  EXPECT_EQ(key_of([&] { open_line("camera-line:Line2", source); }), "LineSelector");
}

// A shutdown path switches the laser off from another thread while the acquisition thread
// streams and fires software triggers: every GenICam access is serialised.
TEST(CameraLineLaser, SwitchingFromAnotherThreadWhileStreaming) {
  FakeGvCamera camera({kXml, 640, 480});
  AravisConfig c = base_config();
  c.trigger = TriggerMode::Software;
  c.frame_rate = 100;
  AravisSource source(c);
  auto laser = open_line("camera-line:Line2", source);
  source.start();
  std::atomic<bool> done{false};
  std::atomic<int> frames{0};
  std::thread acquisition([&] {
    while (!done.load()) {
      FetchResult r = source.next(50ms);
      if (r.status == FetchStatus::Frame) ++frames;
    }
  });
  // Toggle until frames have streamed meanwhile (bounded: the fake triggers at 25 Hz).
  int toggles = 0;
  for (auto until = std::chrono::steady_clock::now() + 10s;
       frames.load() < 3 && std::chrono::steady_clock::now() < until;) {
    laser->set_emission(++toggles % 2 == 1);
  }
  laser->set_emission(true);
  EXPECT_TRUE(laser->switch_off());
  done.store(true);
  acquisition.join();
  EXPECT_EQ(camera.read_register(kLineSource + kLine2), kSourceOff);
  EXPECT_GE(frames.load(), 3);
  EXPECT_GT(toggles, 3);
}
