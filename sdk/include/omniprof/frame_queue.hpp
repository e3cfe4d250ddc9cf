#pragma once
// A bounded hand-off of frames from one thread to another. The ring is allocated once;
// when it is full the producer waits, so a slow consumer holds on to the source's
// buffers (and the source counts what it then cannot deliver) instead of growing memory.
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

#include "omniprof/frame.hpp"

namespace omniprof {

class FrameQueue {
 public:
  explicit FrameQueue(std::size_t capacity);

  /// Waits for room and queues the frame; false (frame left with the caller) once closed.
  bool push(Frame& frame);
  /// Waits for a frame; false when the queue is closed and empty.
  bool pop(Frame& out);
  /// No more frames: push() fails from now on, pop() drains what is queued.
  void close();
  /// Closes and gives back every queued frame's buffer now (the consumer has failed).
  void discard();

  std::size_t capacity() const { return ring_.size(); }
  /// The most frames queued at once, a measure of the consumer's headroom.
  std::size_t high_water() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable not_full_;
  std::condition_variable not_empty_;
  std::vector<Frame> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::size_t high_water_ = 0;
  bool closed_ = false;
};

}  // namespace omniprof
