// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One Foxglove WebSocket client. Its queue is bounded by construction: one pending message
// per channel (a newer one replaces it) and a few control replies; one write in flight.
// A client that never reads just stops getting messages; one that misbehaves is closed.
#include <array>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "foxglove_messages.hpp"
#include "live_hub.hpp"

namespace omniprof::live {

class WsClient : public std::enable_shared_from_this<WsClient> {
 public:
  WsClient(boost::beast::tcp_stream stream, Hub& hub);
  ~WsClient();

  /// Completes the upgrade `request` (already checked to offer the subprotocol) and serves.
  void run(boost::beast::http::request<boost::beast::http::string_body> request);

  // Under hub.mutex(), from any thread:
  void queue_control(std::string text);
  /// Latest wins: replaces what is still pending for the channel. Returns true if it replaced.
  bool offer(std::uint32_t channel, const PendingMessage& message);
  const Subscription* find_subscription(std::uint32_t channel) const;
  void drop_pending() noexcept;
  void set_attached() { attached_ = true; }

 private:
  void on_accept(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec);
  void handle_request(const ClientRequest& request);
  void subscribe(const Subscription& s);
  void unsubscribe(std::uint32_t id);
  void kick();  // under the mutex: make sure a write will run
  void do_write();
  void on_write(boost::beast::error_code ec);
  bool next_message();  // under the mutex: picks what to write next
  void close();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  Hub& hub_;
  boost::beast::flat_buffer read_buffer_;
  // Under hub.mutex():
  std::vector<Subscription> subscriptions_;
  std::vector<PendingMessage> pending_;  // index: channel id - 1
  std::deque<std::string> control_;
  std::size_t next_channel_ = 0;  // round robin over the channels
  bool writing_ = false;
  bool attached_ = false;
  bool closed_ = false;
  // Owned by the write in flight:
  std::array<std::uint8_t, 13> header_{};
  PendingMessage in_flight_;
  std::string in_flight_text_;
  bool in_flight_is_text_ = false;
};

}  // namespace omniprof::live
