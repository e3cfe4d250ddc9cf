// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/live/live_buffer_pool.hpp"

#include <atomic>

namespace omniprof {

std::shared_ptr<std::vector<std::uint8_t>> LiveBufferPool::acquire() {
  for (const auto& b : buffers_) {
    // Only the pool holds it: the server dropped its last copy (a release decrement), so
    // after this fence its writes to the buffer are done.
    if (b.use_count() == 1) {
      std::atomic_thread_fence(std::memory_order_acquire);
      return b;
    }
  }
  return buffers_.emplace_back(std::make_shared<std::vector<std::uint8_t>>());
}

}  // namespace omniprof
