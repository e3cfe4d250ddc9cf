// SPDX-License-Identifier: BSD-3-Clause
// The capture pipeline: the bounded frame hand-off between the recording and the
// processing thread, and run_capture() recording and processing every frame.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "frame_queue.hpp"
#include "omniprof/acquisition/capture_session.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/frame_source.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/sim/sim_source.hpp"

namespace omniprof {
namespace {

// open_source() knows the schemes a program registers.
const bool kSchemesRegistered = (register_sim_source(), true);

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

/// Pops a frame that holds its buffer (a queue without recorded-only entries).
bool pop(FrameQueue& queue, Frame& frame) {
  std::optional<SpilledFrame> spilled;
  const bool ok = queue.pop(frame, spilled);
  EXPECT_FALSE(spilled.has_value());
  return ok;
}

SpilledFrame spilled_frame(std::uint64_t index) {
  SpilledFrame s;
  s.info.index = index;
  s.layout = {nullptr, 4, 1, 4, PixelFormat::Mono8, 8};
  s.offset = 4096 * (index + 1);
  return s;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("omniprof_capture_" + name + "_" + std::to_string(::getpid()));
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
    while (pop(queue, f)) {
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
  ASSERT_TRUE(pop(queue, out));
  EXPECT_EQ(out.info().index, 7U);
  EXPECT_FALSE(pop(queue, out));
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
  while (queue.waiting_producers() == 0) std::this_thread::yield();
  queue.discard();
  producer.join();
  EXPECT_TRUE(refused.load());
  EXPECT_EQ(owner.released.load(), 3);  // two discarded, one refused and dropped by the producer
  Frame out;
  EXPECT_FALSE(pop(queue, out));
}

TEST(FrameQueue, ZeroCapacityIsAConfigError) { EXPECT_THROW(FrameQueue(0), ConfigError); }

TEST(FrameQueue, RecordedOnlyFramesKeepTheirPlaceAndHoldNoBuffer) {
  CountingOwner owner;
  std::uint8_t pixels[4] = {};
  FrameQueue queue(2, 3);
  for (std::uint64_t i = 0; i < 2; ++i) {
    Frame f = make_frame(owner, pixels, i);
    ASSERT_TRUE(queue.try_push(f));
  }
  Frame third = make_frame(owner, pixels, 2);
  EXPECT_FALSE(queue.try_push(third));  // both buffer places taken
  EXPECT_FALSE(third.empty());
  third.reset();  // the caller gives the buffer back and queues the frame as recorded-only
  ASSERT_TRUE(queue.push(spilled_frame(2)));
  ASSERT_TRUE(queue.push(spilled_frame(3)));
  EXPECT_EQ(owner.released.load(), 1);
  Frame f;
  std::optional<SpilledFrame> s;
  ASSERT_TRUE(queue.pop(f, s));  // frame 0 frees a buffer place...
  EXPECT_EQ(f.info().index, 0U);
  f.reset();
  Frame fifth = make_frame(owner, pixels, 4);
  ASSERT_TRUE(queue.try_push(fifth));  // ...which a later frame takes, behind the recorded-only ones
  std::vector<std::uint64_t> order;
  std::vector<bool> recorded_only;
  while (order.size() < 4 && queue.pop(f, s)) {
    order.push_back(s ? s->info.index : f.info().index);
    recorded_only.push_back(s.has_value());
    if (s) {
      EXPECT_TRUE(f.empty());
      EXPECT_EQ(s->offset, 4096 * (s->info.index + 1));
    }
    f.reset();
  }
  EXPECT_EQ(order, (std::vector<std::uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(recorded_only, (std::vector<bool>{false, true, true, false}));
  EXPECT_EQ(queue.high_water(), 2U);
  EXPECT_EQ(queue.behind_high_water(), 4U);
  EXPECT_EQ(owner.released.load(), 4);  // frames 0, 1, 2 and 4: 3 never held one
}

TEST(FrameQueue, AFullSpillWaitsForTheConsumerAndANoSpillQueueRefuses) {
  EXPECT_FALSE(FrameQueue(2).push(spilled_frame(0)));
  FrameQueue queue(1, 1);
  ASSERT_TRUE(queue.push(spilled_frame(0)));
  std::atomic<bool> queued{false};
  std::thread producer([&] { queued = queue.push(spilled_frame(1)); });  // waits: no room
  while (queue.waiting_producers() == 0) std::this_thread::yield();
  EXPECT_FALSE(queued.load());
  Frame f;
  std::optional<SpilledFrame> s;
  ASSERT_TRUE(queue.pop(f, s));
  producer.join();
  EXPECT_TRUE(queued.load());
  ASSERT_TRUE(queue.pop(f, s));
  EXPECT_EQ(s->info.index, 1U);
}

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
  // Poses in frame order; the source stops once recording ends, maybe before the last pose.
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front(), "started");
  EXPECT_EQ(std::count(events.begin(), events.end(), "stopped"), 1);
  std::erase(events, "stopped");
  const std::vector<std::string> expected = {"started", "pose 0", "pose 1", "pose 2",
                                             "pose 3",  "pose 4", "pose 5"};
  EXPECT_EQ(events, expected);
  std::set<std::uint32_t> frames;
  for (const CloudPoint& p : read_cloud(*o.cloud)) frames.insert(p.frame);
  EXPECT_EQ(frames, (std::set<std::uint32_t>{0, 2, 4}));
  fs::remove_all(dir);
}

// Processing far slower than the camera: the frames it has no room for go back to the
// source at once and are read back from frames.raw, in order, with the same result.
TEST(RunCapture, ProcessingThatFallsBehindReadsFramesBackFromTheRecording) {
  const fs::path dir = fresh_dir("spill");
  // Held: processing waits on frame 0 until the source has stopped, so it is behind by the
  // whole recording whatever the speed of this build; recording must not wait for it.
  enum class Pace { Free, Held, Slow };
  const auto capture = [&](const std::string& name, ImageFormat format, int frames, Pace pace,
                           std::vector<std::string>& events) {
    std::mutex mutex;
    std::condition_variable stopped;
    // More buffers than processing holds (one in hand, one queued): the source is never short.
    auto source = open_source("sim:corridor?frames=" + std::to_string(frames) + "&buffers=4");
    CaptureOptions o;
    o.output = dir / name;
    o.format = format;
    o.cloud = dir / (name + ".ply");
    o.queue_depth = 1;
    o.acquisition_stopped = [&] {
      {
        const std::lock_guard lock(mutex);
        events.push_back("stopped");
      }
      stopped.notify_all();
    };
    o.pose_for_frame = [&](const FrameInfo& info) -> std::optional<Eigen::Isometry3d> {
      std::unique_lock lock(mutex);
      if (pace == Pace::Held && info.index == 0) {
        stopped.wait_for(lock, std::chrono::seconds(60),
                         [&] { return std::find(events.begin(), events.end(), "stopped") != events.end(); });
      }
      if (pace == Pace::Slow) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      events.push_back("pose " + std::to_string(info.index));
      return Eigen::Isometry3d::Identity();
    };
    CaptureStats s = run_capture(*source, o);
    EXPECT_TRUE(s.error.empty()) << s.error;
    EXPECT_EQ(s.frames, static_cast<std::uint64_t>(frames));
    EXPECT_EQ(s.profiles, s.frames);
    EXPECT_LE(s.queue_high_water, 1U);
    return s;
  };
  std::vector<std::string> free_events, held_events, png_events;
  const CaptureStats free = capture("free", ImageFormat::Raw, 12, Pace::Free, free_events);
  const CaptureStats held = capture("held", ImageFormat::Raw, 12, Pace::Held, held_events);
  // Frame 0 in processing's hands, frame 1 queued with its buffer, the other ten read back.
  EXPECT_EQ(held.spilled, 10U);
  EXPECT_EQ(held.behind_high_water, 11U);
  ASSERT_FALSE(held_events.empty());
  EXPECT_EQ(held_events.front(), "stopped");  // recording ended before frame 0 was processed
  EXPECT_EQ(held_events.size(), 13U);
  const auto a = read_cloud(dir / "free.ply");
  const auto b = read_cloud(dir / "held.ply");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(free.points, held.points);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].frame, b[i].frame) << i;
    ASSERT_EQ(a[i].ray, b[i].ray) << i;
    ASSERT_EQ(a[i].x, b[i].x) << i;
    ASSERT_EQ(a[i].z, b[i].z) << i;
  }
  // Without a raw container there is nothing to read back: taking frames waits instead.
  const CaptureStats png = capture("png", ImageFormat::Pgm, 4, Pace::Slow, png_events);
  EXPECT_EQ(png.spilled, 0U);
  EXPECT_LE(png.behind_high_water, 1U);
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
