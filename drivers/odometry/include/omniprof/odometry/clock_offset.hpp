#pragma once
// The offset between the odometry sender's clock and this host's monotonic
// clock, from pairs (sender stamp, host receive time). Transport delay only
// ever adds to recv - sent, so the running minimum over a window is the
// estimate least disturbed by delay spikes; the window lets it follow drift.
#include <cstdint>
#include <optional>
#include <vector>

namespace omniprof {

struct ClockOffsetConfig {
  std::size_t window = 256;      ///< latest pairs the minimum is taken over
  std::size_t min_samples = 8;   ///< pairs needed before the estimate is trusted
};

class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(ClockOffsetConfig config = {});

  void add(std::int64_t sender_ns, std::int64_t host_receive_ns);
  /// host = sender + offset; nullopt until min_samples pairs arrived.
  std::optional<std::int64_t> offset_ns() const;
  std::size_t pairs() const { return total_; }
  void reset();

 private:
  ClockOffsetConfig config_;
  std::vector<std::int64_t> deltas_;  // ring of recv - sent
  std::size_t next_ = 0;
  std::size_t total_ = 0;
  std::int64_t minimum_ = 0;
};

}  // namespace omniprof
