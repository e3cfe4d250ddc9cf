// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The offset between the odometry sender's clock and this host's monotonic
// clock, from pairs (sender stamp, host receive time). Transport delay only
// ever adds to recv - sent, so the minimum over a window is the estimate least
// disturbed by delay spikes; the window lets it follow drift. A pair far from
// the others in time (a corrupt or absurd stamp) is an outlier: rejected and
// counted, never adopted, so one bad sample cannot move the clock.
#include <cstdint>
#include <optional>
#include <vector>

namespace omniprof {

struct ClockOffsetConfig {
  std::size_t window = 256;     ///< latest pairs the minimum is taken over
  std::size_t min_samples = 8;  ///< pairs needed before the estimate is trusted
  /// A pair whose recv - sent lies more than this below the estimate claims to have
  /// arrived before it was sent: an outlier.
  std::int64_t max_early_ns = 1'000'000'000;
  /// A pair whose recv - sent lies more than this above the estimate was delayed beyond
  /// any use (or its stamp is absurd): an outlier.
  std::int64_t max_delay_ns = 10'000'000'000;
};

/// Whether a - b lies in [-below, above]; false when the difference overflows int64.
bool difference_within(std::int64_t a, std::int64_t b, std::int64_t below, std::int64_t above);

class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(ClockOffsetConfig config = {});
  /// Adds a pair; false when it is an outlier (rejected and counted). `min_samples`
  /// outliers in a row mean the sender's clock itself jumped (a restart): the estimate
  /// starts again from them.
  bool add(std::int64_t sender_ns, std::int64_t host_receive_ns);
  /// host = sender + offset; nullopt until min_samples pairs arrived.
  std::optional<std::int64_t> offset_ns() const;
  std::size_t pairs() const { return total_; }
  std::uint64_t outliers() const { return outliers_; }
  std::uint64_t restarts() const { return restarts_; }
  void reset();

 private:
  bool is_outlier(std::int64_t delta) const;
  void insert(std::int64_t delta);
  std::int64_t robust_minimum();

  ClockOffsetConfig config_;
  std::vector<std::int64_t> deltas_;    // ring of recv - sent
  std::vector<std::int64_t> scratch_;   // window-sized, for the median (no allocation per pair)
  std::vector<std::int64_t> rejected_;  // the latest run of outliers, for a restart
  std::size_t next_ = 0;
  std::size_t total_ = 0;
  std::int64_t minimum_ = 0;
  std::uint64_t outliers_ = 0;
  std::uint64_t restarts_ = 0;
};

}  // namespace omniprof
