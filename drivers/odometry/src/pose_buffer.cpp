// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/pose_buffer.hpp"

#include <cmath>

#include "omniprof/core/errors.hpp"

namespace omniprof {

PoseBuffer::PoseBuffer(PoseBufferConfig config) : config_(config) {
  if (config_.capacity < 2) throw ConfigError("odometry.capacity", "must be at least 2");
  if (config_.max_gap_ns <= 0) throw ConfigError("odometry.max_gap", "must be positive");
  if (config_.sync_threshold_ns < 0) throw ConfigError("odometry.sync_threshold", "must not be negative");
  ring_.resize(config_.capacity);
}

PushResult PoseBuffer::push(const PoseSample& s) {
  const std::lock_guard lock(mutex_);
  if (!s.position.allFinite() || !s.rotation.coeffs().allFinite()) {
    ++counters_.invalid;
    return PushResult::Invalid;
  }
  if (size_ > 0) {
    const std::int64_t newest = at(size_ - 1).timestamp_ns;
    if (s.timestamp_ns == newest) {
      ++counters_.duplicates;
      return PushResult::Duplicate;
    }
    if (s.timestamp_ns < newest) {
      ++counters_.out_of_order;
      return PushResult::OutOfOrder;
    }
    if (const std::int64_t gap = s.timestamp_ns - newest; gap > config_.max_gap_ns) {
      ++counters_.gaps;
      counters_.longest_gap_ns = std::max(counters_.longest_gap_ns, gap);
    }
  }
  if (size_ == ring_.size()) {
    ring_[head_] = s;
    head_ = (head_ + 1) % ring_.size();
  } else {
    ring_[(head_ + size_) % ring_.size()] = s;
    ++size_;
  }
  ++counters_.accepted;
  return PushResult::Accepted;
}

PoseMatch PoseBuffer::match(std::int64_t t) {
  const PoseMatch m = peek(t);
  count(m.status);
  return m;
}

void PoseBuffer::count(MatchStatus status) {
  const std::lock_guard lock(mutex_);
  if (status == MatchStatus::Matched)
    ++counters_.matched;
  else
    ++counters_.unmatched;
}

PoseMatch PoseBuffer::peek(std::int64_t t) const {
  const std::lock_guard lock(mutex_);
  PoseMatch m;
  if (size_ == 0 || t < at(0).timestamp_ns) {
    m.status = MatchStatus::TooOld;
  } else if (t >= at(size_ - 1).timestamp_ns) {
    m.before_ns = t - at(size_ - 1).timestamp_ns;
    if (m.before_ns == 0) {
      m.status = MatchStatus::Matched;
      m.after_ns = 0;
      m.pose = at(size_ - 1).transform();
    } else {
      m.status = MatchStatus::NotYet;
    }
  } else {
    // First sample later than t (binary search over the ring's logical order).
    std::size_t lo = 0;
    std::size_t hi = size_ - 1;
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (at(mid).timestamp_ns > t)
        hi = mid;
      else
        lo = mid + 1;
    }
    const PoseSample& a = at(lo - 1);
    const PoseSample& b = at(lo);
    m.before_ns = t - a.timestamp_ns;
    m.after_ns = b.timestamp_ns - t;
    // Paper 004, Section III.C, eq. 2: |t_sample - t_frame| <= T_s, for the
    // samples the pose is interpolated from.
    if (m.before_ns == 0) {
      m.status = MatchStatus::Matched;  // on a sample: nothing to interpolate
      m.pose = a.transform();
    } else if (m.before_ns <= config_.sync_threshold_ns && m.after_ns <= config_.sync_threshold_ns) {
      m.status = MatchStatus::Matched;
      m.pose = interpolate(a, b, t);
    } else {
      m.status = MatchStatus::Unsynchronised;
    }
  }
  return m;
}

PoseBufferCounters PoseBuffer::counters() const {
  const std::lock_guard lock(mutex_);
  return counters_;
}

std::size_t PoseBuffer::size() const {
  const std::lock_guard lock(mutex_);
  return size_;
}

std::optional<std::int64_t> PoseBuffer::newest_timestamp() const {
  const std::lock_guard lock(mutex_);
  if (size_ == 0) return std::nullopt;
  return at(size_ - 1).timestamp_ns;
}

std::vector<PoseSample> PoseBuffer::snapshot() const {
  const std::lock_guard lock(mutex_);
  std::vector<PoseSample> out;
  out.reserve(size_);
  for (std::size_t i = 0; i < size_; ++i) out.push_back(at(i));
  return out;
}

}  // namespace omniprof
