// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Frame indices from a camera's frame ids (GigE Vision block ids): unwrapped across the
// 16-bit wrap of GigE Vision 1 (1..65535, then 1 again), continued across reconnections,
// and robust to what packet loss does to ids.
#include <cstdint>

namespace omniprof {

class FrameIndexer {
 public:
  /// `late_window`: how many frames behind the newest one a late frame can be (the
  /// stream's buffer count: Aravis hands an incomplete frame over once it gives up on it).
  explicit FrameIndexer(int late_window) : window_(late_window) {}

  struct Step {
    std::uint64_t index = 0;
    /// Change of the count of dropped frames: the frames skipped before this one, or -1
    /// for a late frame that had been counted as dropped.
    std::int64_t dropped = 0;
  };

  /// The index of the next frame delivered, whose device id is `id`. Id 0 (no GigE Vision
  /// block has it; Aravis reports it for some frames under packet loss) means unknown:
  /// the frame takes the next index and is assumed to be the next id.
  Step next(std::uint64_t id);
  /// The next frame comes over a new connection: it continues after the last index,
  /// whatever its id (the camera may have restarted its counter).
  void reconnect() { fresh_ = true; }

  bool started() const { return started_; }
  std::uint64_t last_index() const { return last_index_; }

 private:
  int window_;
  bool started_ = false;
  bool fresh_ = true;  // the next id starts the count
  std::uint64_t last_id_ = 0;
  std::uint64_t last_index_ = 0;
};

}  // namespace omniprof
