// SPDX-License-Identifier: BSD-3-Clause
#include "frame_indexer.hpp"

namespace omniprof {
namespace {

constexpr std::uint64_t kShortIdMax = 0xFFFF;

// The id after `id`: 16-bit ids wrap from 65535 to 1.
std::uint64_t following(std::uint64_t id) { return id == kShortIdMax ? 1 : id + 1; }

}  // namespace

FrameIndexer::Step FrameIndexer::next(std::uint64_t id) {
  Step step;
  if (id == 0) {
    step.index = started_ ? last_index_ + 1 : 0;
    if (!fresh_) last_id_ = following(last_id_);
  } else if (fresh_) {
    step.index = started_ ? last_index_ + 1 : id;
    last_id_ = id;
    fresh_ = false;
  } else {
    // Signed distance from the newest id so far. Under packet loss Aravis can hand over an
    // incomplete frame after a newer complete one (it waits out the frame retention), so
    // ids also step back; such a late frame keeps its own index and was not dropped.
    auto delta = static_cast<std::int64_t>(id) - static_cast<std::int64_t>(last_id_);
    if (id <= kShortIdMax && last_id_ <= kShortIdMax) {
      if (delta < -0x8000) delta += 0xFFFF;
      if (delta > 0x8000) delta -= 0xFFFF;
    }
    // An id that does not move, or jumps back further than a late frame can be (a camera
    // restarting its counter), counts on.
    if (delta == 0 || delta < -window_) delta = 1;
    if (delta > 0) {
      step.dropped = delta - 1;
      step.index = last_index_ + static_cast<std::uint64_t>(delta);
      last_id_ = id;
    } else {
      const auto back = static_cast<std::uint64_t>(-delta);
      step.index = last_index_ >= back ? last_index_ - back : 0;
      step.dropped = -1;
      started_ = true;
      return step;  // the newest frame stays the reference
    }
  }
  started_ = true;
  last_index_ = step.index;
  return step;
}

}  // namespace omniprof
