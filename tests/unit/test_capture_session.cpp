// The capture pipeline: the bounded frame hand-off between the recording and the
// processing thread, and run_capture() recording and processing every frame.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "omniprof/capture_session.hpp"
#include "omniprof/cloud_reader.hpp"
#include "omniprof/dataset_reader.hpp"
#include "omniprof/errors.hpp"
#include "omniprof/frame_queue.hpp"
#include "omniprof/frame_source.hpp"
#include "omniprof/sensor_config.hpp"

namespace omniprof {
namespace {

namespace fs = std::filesystem;

/// Counts buffers handed back, like a camera's pool.
class CountingOwner final : public FrameBufferOwner {
 public:
  void release(void*) noexcept override { released.fetch_add(1); }
  std::atomic<int> released{0};
};

Frame make_frame(CountingOwner& owner, std::uint8_t* pixels, std::uint64_t index) {
  FrameView view{pixels, 4, 1, 4, PixelFormat::Mono8, 8};
  FrameInfo info;
  info.index = index;
  return Frame(view, info, &owner, pixels);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("omniprof_capture_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(FrameQueue, KeepsOrderAndNeverHoldsMoreThanItsCapacity) {
  CountingOwner owner;
  std::uint8_t pixels[4] = {};
  FrameQueue queue(3);
  std::vector<std::uint64_t> seen;
  std::thread consumer([&] {
    Frame f;
    while (queue.pop(f)) {
      seen.push_back(f.info().index);
      std::this_thread::sleep_for(std::chrono::microseconds(200));  // slower than the producer
      f.reset();
    }
  });
  for (std::uint64_t i = 0; i < 50; ++i) {
    Frame f = make_frame(owner, pixels, i);
    ASSERT_TRUE(queue.push(f));
    EXPECT_TRUE(f.empty());  // the queue took it
  }
  queue.close();
  consumer.join();
  ASSERT_EQ(seen.size(), 50U);
  for (std::uint64_t i = 0; i < 50; ++i) EXPECT_EQ(seen[i], i);
  EXPECT_LE(queue.high_water(), 3U);
  EXPECT_GE(queue.high_water(), 1U);
  EXPECT_EQ(owner.released.load(), 50);
}

TEST(FrameQueue, ClosedQueueRefusesFramesAndDrainsWhatItHolds) {
  CountingOwner owner;
  std::uint8_t pixels[4] = {};
  FrameQueue queue(4);
  Frame a = make_frame(owner, pixels, 7);
  ASSERT_TRUE(queue.push(a));
  queue.close();
  Frame b = make_frame(owner, pixels, 8);
  EXPECT_FALSE(queue.push(b));
  EXPECT_FALSE(b.empty());  // still the caller's
  Frame out;
  ASSERT_TRUE(queue.pop(out));
  EXPECT_EQ(out.info().index, 7U);
  EXPECT_FALSE(queue.pop(out));
}

TEST(FrameQueue, DiscardGivesEveryBufferBackAndWakesAWaitingProducer) {
  CountingOwner owner;
  std::uint8_t pixels[4] = {};
  FrameQueue queue(2);
  for (std::uint64_t i = 0; i < 2; ++i) {
    Frame f = make_frame(owner, pixels, i);
    ASSERT_TRUE(queue.push(f));
  }
  std::atomic<bool> refused{false};
  std::thread producer([&] {
    Frame f = make_frame(owner, pixels, 2);
    refused = !queue.push(f);  // blocks: the queue is full
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  queue.discard();
  producer.join();
  EXPECT_TRUE(refused.load());
  EXPECT_EQ(owner.released.load(), 3);  // two discarded, one refused and dropped by the producer
  Frame out;
  EXPECT_FALSE(queue.pop(out));
}

TEST(FrameQueue, ZeroCapacityIsAConfigError) { EXPECT_THROW(FrameQueue(0), ConfigError); }

TEST(RunCapture, EveryRecordedFrameIsExtractedAndReconstructedInOrder) {
  const fs::path dir = fresh_dir("all");
  // More queue room than the simulator has buffers: taking frames waits for buffers, never loses one.
  auto source = open_source("sim:corridor?frames=24&buffers=2");
  CaptureOptions o;
  o.output = dir / "d";
  o.cloud = dir / "cloud.ply";
  o.queue_depth = 8;
  const CaptureStats s = run_capture(*source, o);
  EXPECT_TRUE(s.error.empty()) << s.error;
  EXPECT_EQ(s.frames, 24U);
  EXPECT_EQ(s.profiles, 24U);
  EXPECT_EQ(s.unposed, 0U);
  EXPECT_GT(s.points, 24U * 100U);
  EXPECT_LE(s.queue_high_water, 8U);
  EXPECT_EQ(read_cloud(*o.cloud).size(), s.points);
  DatasetReader replay(o.output);
  std::uint64_t n = 0;
  for (Frame& f : replay) EXPECT_EQ(f.info().index, n++);
  EXPECT_EQ(n, 24U);
  fs::remove_all(dir);
}

TEST(RunCapture, AStopRequestStillProcessesEveryFrameAlreadyRecorded) {
  const fs::path dir = fresh_dir("stop");
  auto source = open_source("sim:board?frames=1000");
  std::atomic<bool> stop{false};
  CaptureOptions o;
  o.output = dir / "d";
  o.stop = &stop;
  o.progress_interval_s = 0.01;
  o.progress = [&](const CaptureStats& s) {
    if (s.frames >= 5) stop = true;
  };
  const CaptureStats s = run_capture(*source, o);
  EXPECT_TRUE(s.stopped);
  EXPECT_GE(s.frames, 5U);
  EXPECT_LT(s.frames, 1000U);
  EXPECT_EQ(s.profiles, s.frames);
  fs::remove_all(dir);
}

TEST(RunCapture, ACloudOfUnknownFormatFailsBeforeAnyFrame) {
  const fs::path dir = fresh_dir("badcloud");
  auto source = open_source("sim:board?frames=3");
  CaptureOptions o;
  o.output = dir / "d";
  o.cloud = dir / "cloud.xyz";
  EXPECT_THROW(run_capture(*source, o), Error);
  fs::remove_all(dir);
}

// The hooks the device layer uses (apps/omniprof/capture_*.cpp): live poses decide what
// enters the cloud, and the lasers' switches bracket the source's acquisition.
TEST(RunCapture, LivePosesDecideWhatEntersTheCloudAndHooksBracketAcquisition) {
  const fs::path dir = fresh_dir("hooks");
  auto source = open_source("sim:corridor?frames=6&buffers=2");
  std::mutex mutex;
  std::vector<std::string> events;
  const auto log = [&](const std::string& e) {
    const std::lock_guard lock(mutex);
    events.push_back(e);
  };
  CaptureOptions o;
  o.output = dir / "d";
  o.cloud = dir / "cloud.ply";
  o.acquisition_started = [&] { log("started"); };
  o.acquisition_stopped = [&] { log("stopped"); };
  o.pose_for_frame = [&](const FrameInfo& info) -> std::optional<Eigen::Isometry3d> {
    log("pose " + std::to_string(info.index));
    if (info.index % 2 == 1) return std::nullopt;  // flagged: no synchronised odometry
    return Eigen::Isometry3d(Eigen::Translation3d(0.1 * static_cast<double>(info.index), 0, 0));
  };
  const CaptureStats s = run_capture(*source, o);
  EXPECT_TRUE(s.error.empty()) << s.error;
  EXPECT_EQ(s.profiles, 6U);
  EXPECT_EQ(s.unposed, 3U);
  const std::vector<std::string> expected = {"started", "pose 0", "pose 1", "pose 2", "pose 3", "pose 4", "pose 5",
                                             "stopped"};
  EXPECT_EQ(events, expected);
  std::set<std::uint32_t> frames;
  for (const CloudPoint& p : read_cloud(*o.cloud)) frames.insert(p.frame);
  EXPECT_EQ(frames, (std::set<std::uint32_t>{0, 2, 4}));
  fs::remove_all(dir);
}

/// A camera that is gone and never comes back.
class LostSource final : public FrameSource {
 public:
  const SensorConfig& sensor() const override { return sensor_; }
  void start() override {}
  void stop() noexcept override {}
  FetchResult next(std::chrono::milliseconds) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return {FetchStatus::Lost, {}};
  }
  SourceCounters counters() const override { return {}; }
  std::string describe() const override { return "lost:"; }

 private:
  SensorConfig sensor_ = default_sensor_config(64, 48);
};

TEST(RunCapture, ASourceLostBeyondTheLimitEndsWithAnErrorAndTheStopHook) {
  const fs::path dir = fresh_dir("lost");
  LostSource source;
  bool stopped = false;
  CaptureOptions o;
  o.output = dir / "d";
  o.max_lost_s = 0.05;
  o.acquisition_stopped = [&] { stopped = true; };
  const CaptureStats s = run_capture(source, o);
  EXPECT_NE(s.error.find("lost"), std::string::npos) << s.error;
  ASSERT_EQ(s.gaps.size(), 1U);
  EXPECT_EQ(s.gaps[0].resumed_host_ns, 0);
  EXPECT_TRUE(stopped);
  EXPECT_TRUE(fs::exists(dir / "d" / "gaps.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace omniprof
