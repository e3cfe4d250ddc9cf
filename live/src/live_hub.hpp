// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the server's connections share: the channels, the connected WebSocket clients and
// their subscriptions, behind one mutex (held only to move pointers, never across I/O).
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "omniprof/live/live_server.hpp"

namespace omniprof::live {

class WsClient;

/// A message waiting for one client: the latest of its channel.
struct PendingMessage {
  std::shared_ptr<const std::vector<std::uint8_t>> payload;
  std::int64_t time_ns = 0;
  std::uint32_t subscription = 0;
};

class Hub {
 public:
  Hub(std::string name, std::size_t max_clients);

  std::uint32_t add_channel(const LiveChannel& channel);
  bool has_subscribers(std::uint32_t channel) const;
  void publish(std::uint32_t channel, std::int64_t time_ns,
               std::shared_ptr<const std::vector<std::uint8_t>> payload);

  bool full() const;
  /// Registers a client and queues its serverInfo and advertise messages.
  void attach(WsClient& client);
  void detach(WsClient& client) noexcept;

  std::mutex& mutex() const { return mu_; }
  std::size_t channel_count() const;  ///< under mutex()
  LiveServerCounters counters() const;

  std::atomic<std::uint64_t> sent{0};
  std::atomic<std::uint64_t> protocol_errors{0};

 private:
  std::string name_;
  std::string session_id_;
  std::size_t max_clients_;
  mutable std::mutex mu_;
  std::vector<LiveChannel> channels_;  // id = index + 1
  std::vector<int> subscribers_;       // per channel, summed over clients
  std::vector<WsClient*> clients_;     // removed by ~WsClient before it goes
  std::uint64_t accepted_ = 0;
  std::uint64_t published_ = 0;
  std::uint64_t replaced_ = 0;

  friend class WsClient;  // adjusts subscribers_ and replaced_ under mu_
};

}  // namespace omniprof::live
