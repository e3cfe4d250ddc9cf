// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The live odometry of the last few seconds, shared between the receiving
// thread and the acquisition thread: a fixed ring of samples in strictly
// increasing time, and the synchronisation rule that pairs a frame with them.
#include <Eigen/Geometry>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "omniprof/core/pose.hpp"
#include "omniprof/core/pose_match.hpp"

namespace omniprof {

struct PoseBufferConfig {
  std::size_t capacity = 4096;            ///< samples kept; the oldest is dropped first
  std::int64_t max_gap_ns = 200'000'000;  ///< consecutive samples farther apart are counted as a gap
  /// T_s: a frame is matched only when the samples on both sides lie within
  /// this distance of its time (|t_sample - t_frame| <= T_s).
  std::int64_t sync_threshold_ns = 40'000'000;
};

enum class PushResult : std::uint8_t { Accepted, Duplicate, OutOfOrder, Invalid };

struct PoseBufferCounters {
  std::uint64_t accepted = 0;
  std::uint64_t duplicates = 0;    ///< same timestamp as the newest sample
  std::uint64_t out_of_order = 0;  ///< older than the newest sample
  std::uint64_t invalid = 0;       ///< non-finite values
  std::uint64_t gaps = 0;          ///< consecutive accepted samples more than max_gap_ns apart
  std::int64_t longest_gap_ns = 0;
  std::uint64_t matched = 0;
  std::uint64_t unmatched = 0;  ///< match() calls that did not return Matched
};

class PoseBuffer {
 public:
  explicit PoseBuffer(PoseBufferConfig config = {});

  PushResult push(const PoseSample& sample);
  /// The pose at `t_ns` (the samples' clock) under the T_s rule; never extrapolates.
  /// Counted in matched/unmatched.
  PoseMatch match(std::int64_t t_ns);
  /// The same, uncounted: for a caller that asks again once more samples arrived.
  PoseMatch peek(std::int64_t t_ns) const;
  /// Counts the final result of peek() calls.
  void count(MatchStatus status);
  PoseBufferCounters counters() const;
  std::size_t size() const;
  std::optional<std::int64_t> newest_timestamp() const;
  /// Copies of the samples in time order (for recording the odometry used).
  std::vector<PoseSample> snapshot() const;
  const PoseBufferConfig& config() const { return config_; }

 private:
  const PoseSample& at(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }

  PoseBufferConfig config_;
  mutable std::mutex mutex_;
  std::vector<PoseSample> ring_;
  std::size_t head_ = 0;  // index of the oldest sample
  std::size_t size_ = 0;
  PoseBufferCounters counters_;
};

}  // namespace omniprof
