// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Payload buffers for LiveServer::publish() without an allocation per message: a buffer
// comes back to the pool when the last client is done with it, and keeps its capacity.
#include <cstdint>
#include <memory>
#include <vector>

namespace omniprof {

class LiveBufferPool {
 public:
  /// A buffer no client holds any more (a new one when all are in use). Producer thread only.
  std::shared_ptr<std::vector<std::uint8_t>> acquire();

 private:
  std::vector<std::shared_ptr<std::vector<std::uint8_t>>> buffers_;
};

}  // namespace omniprof
