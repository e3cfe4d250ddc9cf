// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/clock_offset.hpp"

#include <algorithm>

#include "omniprof/core/errors.hpp"

namespace omniprof {

ClockOffsetEstimator::ClockOffsetEstimator(ClockOffsetConfig config) : config_(config) {
  if (config_.window == 0) throw ConfigError("odometry.clock_window", "must be positive");
  if (config_.min_samples == 0 || config_.min_samples > config_.window) {
    throw ConfigError("odometry.clock_min_samples", "must be between 1 and the window");
  }
  if (config_.max_early_ns <= 0 || config_.max_delay_ns <= 0) {
    throw ConfigError("odometry.clock_outlier", "outlier bounds must be positive");
  }
  deltas_.assign(config_.window, 0);
  scratch_.reserve(config_.window);
  rejected_.reserve(config_.min_samples);
}

bool difference_within(std::int64_t a, std::int64_t b, std::int64_t below, std::int64_t above) {
  std::int64_t d = 0;
  return !__builtin_sub_overflow(a, b, &d) && d >= -below && d <= above;
}

bool ClockOffsetEstimator::is_outlier(std::int64_t delta) const {
  return total_ >= config_.min_samples &&
         !difference_within(delta, minimum_, config_.max_early_ns, config_.max_delay_ns);
}

bool ClockOffsetEstimator::add(std::int64_t sender_ns, std::int64_t host_receive_ns) {
  std::int64_t delta = 0;
  if (__builtin_sub_overflow(host_receive_ns, sender_ns, &delta) || is_outlier(delta)) {
    ++outliers_;
    rejected_.push_back(delta);  // capacity min_samples: cleared before it is exceeded
    if (rejected_.size() == config_.min_samples) {
      // As many outliers in a row as it takes to trust an estimate: the sender's clock jumped.
      const std::vector<std::int64_t> restart = rejected_;
      reset();
      ++restarts_;
      for (const std::int64_t d : restart) insert(d);
    }
    return false;
  }
  rejected_.clear();
  insert(delta);
  return true;
}

void ClockOffsetEstimator::insert(std::int64_t delta) {
  deltas_[next_] = delta;
  next_ = (next_ + 1) % deltas_.size();
  ++total_;
  minimum_ = robust_minimum();
}

// The minimum of the window's pairs that lie within the outlier bounds of their median:
// outliers that got in while the estimate was still untrusted do not become it.
std::int64_t ClockOffsetEstimator::robust_minimum() {
  const std::size_t used = std::min(total_, deltas_.size());
  scratch_.assign(deltas_.begin(), deltas_.begin() + static_cast<std::ptrdiff_t>(used));
  const auto middle = scratch_.begin() + static_cast<std::ptrdiff_t>(used / 2);
  std::nth_element(scratch_.begin(), middle, scratch_.end());
  const std::int64_t median = *middle;
  std::int64_t best = median;
  for (std::size_t i = 0; i < used; ++i) {
    if (difference_within(deltas_[i], median, config_.max_delay_ns, 0)) best = std::min(best, deltas_[i]);
  }
  return best;
}

std::optional<std::int64_t> ClockOffsetEstimator::offset_ns() const {
  if (total_ < config_.min_samples) return std::nullopt;
  return minimum_;
}

void ClockOffsetEstimator::reset() {
  std::fill(deltas_.begin(), deltas_.end(), 0);
  next_ = 0;
  total_ = 0;
  minimum_ = 0;
  rejected_.clear();
}

}  // namespace omniprof
