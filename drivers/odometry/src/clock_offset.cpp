#include "omniprof/odometry/clock_offset.hpp"

#include <algorithm>

#include "omniprof/core/errors.hpp"

namespace omniprof {

ClockOffsetEstimator::ClockOffsetEstimator(ClockOffsetConfig config) : config_(config) {
  if (config_.window == 0) throw ConfigError("odometry.clock_window", "must be positive");
  if (config_.min_samples == 0 || config_.min_samples > config_.window) {
    throw ConfigError("odometry.clock_min_samples", "must be between 1 and the window");
  }
  deltas_.assign(config_.window, 0);
}

void ClockOffsetEstimator::add(std::int64_t sender_ns, std::int64_t host_receive_ns) {
  const std::int64_t delta = host_receive_ns - sender_ns;
  const std::int64_t leaving = deltas_[next_];
  const bool full = total_ >= deltas_.size();
  deltas_[next_] = delta;
  next_ = (next_ + 1) % deltas_.size();
  ++total_;
  const std::size_t used = std::min(total_, deltas_.size());
  if (used == 1) {
    minimum_ = delta;
  } else if (delta <= minimum_) {
    minimum_ = delta;
  } else if (full && leaving == minimum_) {
    // The minimum left the window: rescan (window-sized, no allocation).
    minimum_ = *std::min_element(deltas_.begin(), deltas_.end());
  }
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
}

}  // namespace omniprof
