// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A bounded, ordered hand-off of frames from one thread to another. Two kinds of entry:
// frames that hold a source buffer (at most `capacity` of them), and recorded-only frames
// whose buffer already went back to the source, to be read back from the recording (at
// most `spill_capacity`). The ring is allocated once. When a bound is reached the producer
// waits, so a consumer that falls far behind holds up the source instead of growing memory.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "omniprof/core/frame.hpp"

namespace omniprof {

/// A frame kept only in the recording: what it is, and where its pixels are.
struct SpilledFrame {
  FrameInfo info;
  FrameView layout;          ///< size and pixel format; `data` is null
  std::uint64_t offset = 0;  ///< of its pixels in frames.raw
};

class FrameQueue {
 public:
  /// Throws ConfigError for a capacity of 0.
  explicit FrameQueue(std::size_t capacity, std::size_t spill_capacity = 0);

  /// Waits for room and queues the frame; false (frame left with the caller) once closed.
  bool push(Frame& frame);
  /// Queues the frame only if a buffer-holding place is free now; false leaves it with the caller.
  bool try_push(Frame& frame);
  /// Waits for room among the recorded-only entries and queues one; false once closed
  /// (or when the queue takes none).
  bool push(const SpilledFrame& frame);
  /// Waits for the oldest entry: a frame into `frame`, or a recorded-only one into
  /// `spilled` (the other left empty). False when the queue is closed and empty.
  bool pop(Frame& frame, std::optional<SpilledFrame>& spilled);
  /// No more frames: push() fails from now on, pop() drains what is queued.
  void close();
  /// Closes and gives back every queued frame's buffer now (the consumer has failed).
  void discard();

  std::size_t capacity() const { return capacity_; }
  std::size_t spill_capacity() const { return spill_capacity_; }
  /// The most buffer-holding frames queued at once, a measure of the consumer's headroom.
  std::size_t high_water() const;
  /// The most entries of both kinds queued at once: how far the consumer fell behind.
  std::size_t behind_high_water() const;
  /// Producers blocked in push() for want of room (tests wait on it instead of sleeping).
  std::size_t waiting_producers() const;

 private:
  struct Slot {
    Frame frame;
    SpilledFrame spilled;
    bool is_spilled = false;
  };
  bool has_room(bool spilled) const;
  void put(Frame* frame, const SpilledFrame* spilled);
  void wait_for_room(std::unique_lock<std::mutex>& lock, bool spilled);

  mutable std::mutex mutex_;
  std::condition_variable not_full_;
  std::condition_variable not_empty_;
  std::size_t capacity_;
  std::size_t spill_capacity_;
  std::vector<Slot> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;    // entries of both kinds
  std::size_t holding_ = 0;  // of those, frames holding a buffer
  std::size_t high_water_ = 0;
  std::size_t behind_high_water_ = 0;
  std::size_t waiting_ = 0;
  bool closed_ = false;
};

}  // namespace omniprof
