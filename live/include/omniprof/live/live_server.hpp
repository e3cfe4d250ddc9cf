// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The live view's server: one port, HTTP for the page (static files from an assets folder)
// and the Foxglove WebSocket protocol v1 (subprotocol foxglove.websocket.v1) for data.
// Publishing never waits for a client: each client holds at most the latest message of
// each channel it subscribes to (latest wins), plus the one being written.
// docs/live.md describes the protocol as served.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "omniprof/live/listen_address.hpp"

namespace omniprof {

struct LiveServerOptions {
  ListenAddress listen;
  std::filesystem::path assets;   ///< folder served over HTTP ("/" is index.html); empty: no page
  std::string name = "omniprof";  ///< serverInfo name
  std::size_t max_clients = 64;   ///< WebSocket clients at once; more are refused
};

/// A channel as advertised: encoding "cdr" + schema encoding "ros2msg", or "json" + "jsonschema".
struct LiveChannel {
  std::string topic;
  std::string encoding;
  std::string schema_name;
  std::string schema;
  std::string schema_encoding;
};

struct LiveServerCounters {
  std::uint64_t clients = 0;          ///< connected WebSocket clients now
  std::uint64_t accepted = 0;         ///< WebSocket clients ever accepted
  std::uint64_t published = 0;        ///< publish() calls
  std::uint64_t sent = 0;             ///< messages written to clients
  std::uint64_t replaced = 0;         ///< messages a client never got because a newer one replaced it
  std::uint64_t protocol_errors = 0;  ///< bad client messages answered with a status
};

class LiveServer {
 public:
  using ChannelId = std::uint32_t;

  /// Binds and starts serving on a thread of its own. Throws IoError naming the address for
  /// a port in use or a bind refused.
  explicit LiveServer(LiveServerOptions options);
  ~LiveServer();  ///< closes every connection and joins the thread
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  /// The bound endpoint (the real port when 0 was asked for).
  ListenAddress local_address() const;
  /// Adds a channel before or while serving; it is advertised to every client.
  ChannelId add_channel(const LiveChannel& channel);
  /// Whether any client subscribes to `channel` now (skip encoding when none does).
  bool has_subscribers(ChannelId channel) const;
  /// Hands `payload` to the subscribers of `channel`; returns at once whatever the clients
  /// do. The buffer is shared, not copied: the caller must not change it while a client
  /// still holds it (LiveBufferPool hands out buffers that are free again).
  void publish(ChannelId channel, std::int64_t time_ns,
               std::shared_ptr<const std::vector<std::uint8_t>> payload);
  LiveServerCounters counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniprof
