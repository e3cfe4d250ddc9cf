// SPDX-License-Identifier: BSD-3-Clause
#include "frame_queue.hpp"

#include <algorithm>

#include "omniprof/core/errors.hpp"

namespace omniprof {

FrameQueue::FrameQueue(std::size_t capacity, std::size_t spill_capacity)
    : capacity_(capacity), spill_capacity_(spill_capacity), ring_(capacity + spill_capacity) {
  if (capacity == 0) throw ConfigError("queue", "a frame queue needs room for at least one frame");
}

bool FrameQueue::has_room(bool spilled) const {
  return spilled ? count_ - holding_ < spill_capacity_ : holding_ < capacity_;
}

void FrameQueue::put(Frame* frame, const SpilledFrame* spilled) {
  Slot& slot = ring_[(head_ + count_) % ring_.size()];
  slot.is_spilled = spilled != nullptr;
  if (spilled != nullptr) {
    slot.spilled = *spilled;
  } else {
    slot.frame = std::move(*frame);
    ++holding_;
  }
  ++count_;
  high_water_ = std::max(high_water_, holding_);
  behind_high_water_ = std::max(behind_high_water_, count_);
}

void FrameQueue::wait_for_room(std::unique_lock<std::mutex>& lock, bool spilled) {
  ++waiting_;
  not_full_.wait(lock, [&] { return closed_ || has_room(spilled); });
  --waiting_;
}

bool FrameQueue::push(Frame& frame) {
  std::unique_lock lock(mutex_);
  wait_for_room(lock, false);
  if (closed_) return false;
  put(&frame, nullptr);
  lock.unlock();
  not_empty_.notify_one();
  return true;
}

bool FrameQueue::try_push(Frame& frame) {
  std::unique_lock lock(mutex_);
  if (closed_ || !has_room(false)) return false;
  put(&frame, nullptr);
  lock.unlock();
  not_empty_.notify_one();
  return true;
}

bool FrameQueue::push(const SpilledFrame& frame) {
  std::unique_lock lock(mutex_);
  if (spill_capacity_ == 0) return false;
  wait_for_room(lock, true);
  if (closed_) return false;
  put(nullptr, &frame);
  lock.unlock();
  not_empty_.notify_one();
  return true;
}

bool FrameQueue::pop(Frame& frame, std::optional<SpilledFrame>& spilled) {
  std::unique_lock lock(mutex_);
  not_empty_.wait(lock, [this] { return closed_ || count_ > 0; });
  if (count_ == 0) return false;
  Slot& slot = ring_[head_];
  if (slot.is_spilled) {
    spilled = slot.spilled;
    frame.reset();
  } else {
    frame = std::move(slot.frame);
    spilled.reset();
    --holding_;
  }
  head_ = (head_ + 1) % ring_.size();
  --count_;
  lock.unlock();
  // Both kinds of producer wait on the one condition: a freed place of either kind wakes them.
  not_full_.notify_all();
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
    for (; count_ > 0; --count_, head_ = (head_ + 1) % ring_.size()) {
      if (!ring_[head_].is_spilled) dropped.push_back(std::move(ring_[head_].frame));
    }
    holding_ = 0;
  }
  not_full_.notify_all();
  not_empty_.notify_all();
}

std::size_t FrameQueue::high_water() const {
  const std::lock_guard lock(mutex_);
  return high_water_;
}

std::size_t FrameQueue::behind_high_water() const {
  const std::lock_guard lock(mutex_);
  return behind_high_water_;
}

std::size_t FrameQueue::waiting_producers() const {
  const std::lock_guard lock(mutex_);
  return waiting_;
}

}  // namespace omniprof
