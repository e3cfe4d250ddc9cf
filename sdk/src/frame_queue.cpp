#include "omniprof/frame_queue.hpp"

#include <algorithm>

#include "omniprof/errors.hpp"

namespace omniprof {

FrameQueue::FrameQueue(std::size_t capacity) : ring_(capacity) {
  if (capacity == 0) throw ConfigError("queue", "a frame queue needs room for at least one frame");
}

bool FrameQueue::push(Frame& frame) {
  std::unique_lock lock(mutex_);
  not_full_.wait(lock, [this] { return closed_ || count_ < ring_.size(); });
  if (closed_) return false;
  ring_[(head_ + count_) % ring_.size()] = std::move(frame);
  ++count_;
  high_water_ = std::max(high_water_, count_);
  lock.unlock();
  not_empty_.notify_one();
  return true;
}

bool FrameQueue::pop(Frame& out) {
  std::unique_lock lock(mutex_);
  not_empty_.wait(lock, [this] { return closed_ || count_ > 0; });
  if (count_ == 0) return false;
  out = std::move(ring_[head_]);
  head_ = (head_ + 1) % ring_.size();
  --count_;
  lock.unlock();
  not_full_.notify_one();
  return true;
}

void FrameQueue::close() {
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
  }
  not_full_.notify_all();
  not_empty_.notify_all();
}

void FrameQueue::discard() {
  std::vector<Frame> dropped;
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
    for (; count_ > 0; --count_, head_ = (head_ + 1) % ring_.size()) dropped.push_back(std::move(ring_[head_]));
  }
  not_full_.notify_all();
  not_empty_.notify_all();
}

std::size_t FrameQueue::high_water() const {
  const std::lock_guard lock(mutex_);
  return high_water_;
}

}  // namespace omniprof
