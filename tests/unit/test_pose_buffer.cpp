// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <limits>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "omniprof/core/pose.hpp"
#include "omniprof/odometry/clock_offset.hpp"
#include "omniprof/odometry/odometry_source.hpp"
#include "omniprof/odometry/pose_buffer.hpp"

using namespace omniprof;

namespace {

constexpr std::int64_t kMs = 1'000'000;

PoseSample at(std::int64_t t, double x) {
  PoseSample s;
  s.timestamp_ns = t;
  s.position = {x, 0, 0};
  s.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(x * 0.1, Eigen::Vector3d::UnitZ()));
  return s;
}

PoseBufferConfig config(std::size_t capacity = 16, std::int64_t sync_ms = 30, std::int64_t gap_ms = 50) {
  PoseBufferConfig c;
  c.capacity = capacity;
  c.sync_threshold_ns = sync_ms * kMs;
  c.max_gap_ns = gap_ms * kMs;
  return c;
}

}  // namespace

TEST(PoseBuffer, InterpolatesLikePoseAt) {
  PoseBuffer buffer(config());
  std::vector<PoseSample> samples;
  for (int i = 0; i < 10; ++i) {
    samples.push_back(at(i * 20 * kMs, i * 0.5));
    EXPECT_EQ(buffer.push(samples.back()), PushResult::Accepted);
  }
  for (const std::int64_t t : {0 * kMs, 7 * kMs, 95 * kMs, 180 * kMs}) {
    const PoseMatch m = buffer.match(t);
    ASSERT_EQ(m.status, MatchStatus::Matched) << t;
    EXPECT_TRUE(m.pose.isApprox(*pose_at(samples, t), 1e-12)) << t;
  }
  const PoseMatch m = buffer.match(95 * kMs);
  EXPECT_EQ(m.before_ns, 15 * kMs);
  EXPECT_EQ(m.after_ns, 5 * kMs);
}

TEST(PoseBuffer, RejectsAndCountsDuplicatesOutOfOrderAndInvalid) {
  PoseBuffer buffer(config());
  EXPECT_EQ(buffer.push(at(100, 1)), PushResult::Accepted);
  EXPECT_EQ(buffer.push(at(100, 2)), PushResult::Duplicate);
  EXPECT_EQ(buffer.push(at(50, 2)), PushResult::OutOfOrder);
  PoseSample bad = at(200, 1);
  bad.position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(buffer.push(bad), PushResult::Invalid);
  const PoseBufferCounters c = buffer.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.duplicates, 1u);
  EXPECT_EQ(c.out_of_order, 1u);
  EXPECT_EQ(c.invalid, 1u);
  EXPECT_EQ(buffer.size(), 1u);
}

TEST(PoseBuffer, MemoryIsBoundedByTheRing) {
  PoseBuffer buffer(config(8));
  for (int i = 0; i < 100; ++i) buffer.push(at(i * 10 * kMs, i));
  EXPECT_EQ(buffer.size(), 8u);
  const auto kept = buffer.snapshot();
  EXPECT_EQ(kept.front().timestamp_ns, 92 * 10 * kMs);
  EXPECT_EQ(kept.back().timestamp_ns, 99 * 10 * kMs);
  EXPECT_EQ(buffer.match(500 * kMs).status, MatchStatus::TooOld);
  EXPECT_EQ(buffer.match(955 * kMs).status, MatchStatus::Matched);
}

TEST(PoseBuffer, GapsAreFlagged) {
  PoseBuffer buffer(config(16, 30, 50));
  buffer.push(at(0, 0));
  buffer.push(at(40 * kMs, 1));
  buffer.push(at(140 * kMs, 2));  // 100 ms after the previous sample
  buffer.push(at(160 * kMs, 3));
  const PoseBufferCounters c = buffer.counters();
  EXPECT_EQ(c.gaps, 1u);
  EXPECT_EQ(c.longest_gap_ns, 100 * kMs);
}

// Paper 004 Section III.C: a frame is paired with odometry only when the
// samples it is interpolated from lie within T_s of it.
TEST(PoseBuffer, FramesOutsideTsAreFlaggedNeverMerged) {
  PoseBuffer buffer(config(16, 30, 1000));
  buffer.push(at(0, 0));
  buffer.push(at(20 * kMs, 1));
  buffer.push(at(120 * kMs, 2));  // a 100 ms hole
  EXPECT_EQ(buffer.match(10 * kMs).status, MatchStatus::Matched);
  EXPECT_EQ(buffer.match(25 * kMs).status,
            MatchStatus::Unsynchronised);  // 5 ms from one sample, 95 from the next
  EXPECT_EQ(buffer.match(25 * kMs).after_ns, 95 * kMs);
  EXPECT_EQ(buffer.match(50 * kMs).status, MatchStatus::Unsynchronised);
  EXPECT_EQ(buffer.match(100 * kMs).status, MatchStatus::Unsynchronised);
  EXPECT_EQ(buffer.match(120 * kMs).status, MatchStatus::Matched);  // exactly on the newest sample
  EXPECT_EQ(buffer.match(121 * kMs).status, MatchStatus::NotYet);
  EXPECT_EQ(buffer.match(-1).status, MatchStatus::TooOld);
  const PoseBufferCounters c = buffer.counters();
  EXPECT_EQ(c.matched + c.unmatched, 8u);
  // peek() answers the same without counting; count() books a final answer once.
  EXPECT_EQ(buffer.peek(25 * kMs).status, MatchStatus::Unsynchronised);
  EXPECT_EQ(buffer.peek(10 * kMs).status, MatchStatus::Matched);
  EXPECT_EQ(buffer.counters().matched + buffer.counters().unmatched, 8u);
  buffer.count(MatchStatus::Matched);
  EXPECT_EQ(buffer.counters().matched, c.matched + 1);
}

TEST(PoseBuffer, ProducerAndConsumerThreads) {
  PoseBuffer buffer(config(64, 30, 1000));
  std::thread producer([&] {
    for (int i = 0; i < 20000; ++i) buffer.push(at(i * kMs, i * 1e-3));
  });
  std::uint64_t matched = 0;
  while (buffer.counters().accepted < 20000) {
    if (const auto newest = buffer.newest_timestamp(); newest && *newest > 10 * kMs) {
      const PoseMatch m = buffer.match(*newest - 5 * kMs - kMs / 2);
      if (m.status == MatchStatus::Matched) {
        ++matched;
        EXPECT_NEAR(m.pose.translation().x(), static_cast<double>(*newest - 5 * kMs - kMs / 2) / kMs * 1e-3,
                    1e-9);
      }
    }
  }
  producer.join();
  EXPECT_EQ(buffer.counters().accepted, 20000u);
  EXPECT_EQ(buffer.size(), 64u);
  EXPECT_EQ(buffer.counters().matched, matched);
}

TEST(ClockOffset, RunningMinimumIgnoresDelaySpikes) {
  ClockOffsetEstimator clock({64, 8});
  std::mt19937 rng(7);
  std::exponential_distribution<double> jitter(1.0 / (3.0 * kMs));
  const std::int64_t offset = 5'000 * kMs;  // host runs 5 s ahead of the robot
  const std::int64_t latency = 1 * kMs;     // the fastest a packet ever gets through
  for (int i = 0; i < 200; ++i) {
    const std::int64_t sent = i * 10 * kMs;
    std::int64_t delay = latency + static_cast<std::int64_t>(jitter(rng));
    if (i % 17 == 0) delay += 400 * kMs;  // a stall
    clock.add(sent, sent + offset + delay);
    if (i < 7) EXPECT_FALSE(clock.offset_ns().has_value());
  }
  ASSERT_TRUE(clock.offset_ns().has_value());
  EXPECT_GE(*clock.offset_ns(), offset + latency);
  EXPECT_LT(*clock.offset_ns(), offset + latency + kMs / 2);
}

TEST(ClockOffset, WindowFollowsDrift) {
  ClockOffsetEstimator clock({16, 4});
  for (int i = 0; i < 16; ++i) clock.add(i, i + 1000);
  EXPECT_EQ(*clock.offset_ns(), 1000);
  for (int i = 16; i < 32; ++i) clock.add(i, i + 2000);  // the old minimum leaves the window
  EXPECT_EQ(*clock.offset_ns(), 2000);
  clock.add(40, 40 + 1500);
  EXPECT_EQ(*clock.offset_ns(), 1500);
  clock.reset();
  EXPECT_FALSE(clock.offset_ns().has_value());
}

// Stamps far from the others in time (hardening: one UDP sample stamped now + 1e18 ns, a
// sender time of INT64_MIN) are rejected and counted, never adopted.
TEST(ClockOffset, OutlierStampsAreRejectedNotAdopted) {
  ClockOffsetEstimator clock({64, 8});
  const std::int64_t offset = 5'000 * kMs;
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(clock.add(i * 10 * kMs, i * 10 * kMs + offset + kMs));
  const std::int64_t before = *clock.offset_ns();
  EXPECT_FALSE(clock.add(500 * kMs + 1'000'000'000'000'000'000, 500 * kMs + offset));
  EXPECT_FALSE(clock.add(std::numeric_limits<std::int64_t>::min(), 510 * kMs + offset));
  EXPECT_FALSE(clock.add(std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::min()));
  EXPECT_EQ(clock.outliers(), 3u);
  EXPECT_EQ(*clock.offset_ns(), before);
  EXPECT_TRUE(clock.add(520 * kMs, 520 * kMs + offset + kMs));
}

TEST(ClockOffset, AnOutlierWhileWarmingUpDoesNotBecomeTheEstimate) {
  ClockOffsetEstimator clock({64, 8});
  const std::int64_t offset = 2'000 * kMs;
  clock.add(1'000'000'000'000'000'000, 0);  // the very first pair is absurd
  for (int i = 1; i < 30; ++i) clock.add(i * 10 * kMs, i * 10 * kMs + offset + kMs);
  ASSERT_TRUE(clock.offset_ns().has_value());
  EXPECT_EQ(*clock.offset_ns(), offset + kMs);
}

TEST(ClockOffset, ASenderClockThatJumpsIsFollowedAfterMinSamplesPairs) {
  ClockOffsetEstimator clock({64, 8});
  for (int i = 0; i < 40; ++i) clock.add(i * 10 * kMs, i * 10 * kMs + 1'000 * kMs);
  // The robot's computer restarts: its clock now reads 100 s less.
  for (int i = 40; i < 48; ++i) clock.add(i * 10 * kMs - 100'000 * kMs, i * 10 * kMs + 1'000 * kMs);
  EXPECT_EQ(clock.restarts(), 1u);
  ASSERT_TRUE(clock.offset_ns().has_value());
  EXPECT_EQ(*clock.offset_ns(), 101'000 * kMs);
}

namespace {
// A link fed directly, to exercise OdometrySource's own handling of what arrives.
class DirectOdometry final : public OdometrySource {
 public:
  explicit DirectOdometry(OdometryConfig config) : OdometrySource(config) {}
  std::string describe() const override { return "direct"; }
  void receive(std::int64_t sender_ns, std::int64_t host_ns) {
    PoseSample s;
    s.timestamp_ns = sender_ns;
    s.position = Eigen::Vector3d(static_cast<double>(sender_ns % 1000), 0, 0);
    ingest(s, host_ns);
  }
};
}  // namespace

TEST(OdometrySourceTime, OneAbsurdStampDoesNotMakeLaterSamplesOutOfOrder) {
  for (const ClockMode mode : {ClockMode::Estimate, ClockMode::Host}) {
    OdometryConfig config;
    config.clock_mode = mode;
    DirectOdometry link(config);
    const std::int64_t offset = mode == ClockMode::Host ? 0 : 3'000 * kMs;
    for (int i = 0; i < 30; ++i) {
      const std::int64_t t = (1000 + i * 10) * kMs;
      if (i == 15) link.receive(t + 1'000'000'000'000'000'000, t + offset);
      link.receive(t, t + offset + kMs);
    }
    const OdometryHealth h = link.health();
    EXPECT_EQ(h.time_outliers, 1u);
    EXPECT_EQ(h.buffer.accepted, 30u);
    EXPECT_EQ(h.buffer.out_of_order, 0u);
  }
}
