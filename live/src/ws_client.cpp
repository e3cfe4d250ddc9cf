// SPDX-License-Identifier: BSD-3-Clause
#include "ws_client.hpp"

#include <fmt/format.h>

#include <boost/asio/post.hpp>
#include <cstring>

namespace omniprof::live {
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

namespace {
constexpr std::size_t kMaxControl = 64;  // replies a client may leave unread before it is closed
constexpr std::size_t kMaxClientMessage = 64 * 1024;
}  // namespace

WsClient::WsClient(beast::tcp_stream stream, Hub& hub) : ws_(std::move(stream)), hub_(hub) {}

WsClient::~WsClient() { hub_.detach(*this); }

void WsClient::run(http::request<http::string_body> request) {
  beast::get_lowest_layer(ws_).expires_never();
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
    res.set(http::field::sec_websocket_protocol, kSubprotocol);
    res.set(http::field::server, "omniprof");
  }));
  ws_.read_message_max(kMaxClientMessage);
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
}

void WsClient::on_accept(beast::error_code ec) {
  if (ec) return;
  hub_.attach(*this);
  do_read();
}

void WsClient::do_read() {
  ws_.async_read(read_buffer_,
                 [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
}

void WsClient::on_read(beast::error_code ec) {
  if (ec) {  // closed, vanished, or a frame Beast rejects (garbage, oversized): the client goes
    close();
    return;
  }
  ClientRequest request;
  if (ws_.got_text()) {
    request = parse_client_message(beast::buffers_to_string(read_buffer_.data()));
  } else {
    request.error = "binary client messages are not supported (no clientPublish capability)";
  }
  read_buffer_.consume(read_buffer_.size());
  handle_request(request);
  if (!closed_) do_read();
}

void WsClient::handle_request(const ClientRequest& request) {
  const std::lock_guard lock(hub_.mutex());
  if (!request.error.empty()) {
    hub_.protocol_errors.fetch_add(1);
    queue_control(status_json(StatusLevel::Error, request.error));
  }
  for (const Subscription& s : request.subscribe) subscribe(s);
  for (std::uint32_t id : request.unsubscribe) unsubscribe(id);
}

void WsClient::subscribe(const Subscription& s) {
  const auto error = [&](const std::string& message) {
    hub_.protocol_errors.fetch_add(1);
    queue_control(status_json(StatusLevel::Warning, message));
  };
  if (s.channel == 0 || s.channel > hub_.channel_count())
    return error(fmt::format("unknown channel {}", s.channel));
  for (const Subscription& have : subscriptions_) {
    if (have.id == s.id) return error(fmt::format("subscription id {} is already in use", s.id));
    if (have.channel == s.channel) return error(fmt::format("channel {} is already subscribed", s.channel));
  }
  subscriptions_.push_back(s);
  ++hub_.subscribers_[s.channel - 1];
}

void WsClient::unsubscribe(std::uint32_t id) {
  for (auto it = subscriptions_.begin(); it != subscriptions_.end(); ++it) {
    if (it->id != id) continue;
    --hub_.subscribers_[it->channel - 1];
    if (it->channel <= pending_.size()) pending_[it->channel - 1] = {};
    subscriptions_.erase(it);
    return;
  }
  hub_.protocol_errors.fetch_add(1);
  queue_control(status_json(StatusLevel::Warning, fmt::format("unknown subscription {}", id)));
}

void WsClient::queue_control(std::string text) {
  if (closed_) return;
  if (control_.size() >= kMaxControl) {
    // It sends requests but reads none of the replies: not a client to keep.
    closed_ = true;
    boost::asio::post(ws_.get_executor(), [self = weak_from_this()] {
      if (auto s = self.lock()) beast::get_lowest_layer(s->ws_).close();
    });
    return;
  }
  control_.push_back(std::move(text));
  kick();
}

bool WsClient::offer(std::uint32_t channel, const PendingMessage& message) {
  if (closed_) return false;
  if (pending_.size() < channel) pending_.resize(channel);
  PendingMessage& slot = pending_[channel - 1];
  const bool replaced = slot.payload != nullptr;
  slot = message;
  kick();
  return replaced;
}

const Subscription* WsClient::find_subscription(std::uint32_t channel) const {
  for (const Subscription& s : subscriptions_) {
    if (s.channel == channel) return &s;
  }
  return nullptr;
}

void WsClient::drop_pending() noexcept {
  for (const Subscription& s : subscriptions_) --hub_.subscribers_[s.channel - 1];
  subscriptions_.clear();
  pending_.clear();
  control_.clear();
}

void WsClient::kick() {
  if (writing_ || !attached_) return;
  writing_ = true;  // reserved for the write that do_write() starts on the I/O thread
  boost::asio::post(ws_.get_executor(), [self = weak_from_this()] {
    if (auto s = self.lock()) s->do_write();
  });
}

bool WsClient::next_message() {
  if (!control_.empty()) {
    in_flight_text_ = std::move(control_.front());
    control_.pop_front();
    in_flight_is_text_ = true;
    return true;
  }
  for (std::size_t k = 0; k < pending_.size(); ++k) {
    PendingMessage& slot = pending_[(next_channel_ + k) % pending_.size()];
    if (!slot.payload) continue;
    next_channel_ = (next_channel_ + k + 1) % pending_.size();
    in_flight_ = std::move(slot);
    slot = {};
    in_flight_is_text_ = false;
    return true;
  }
  return false;
}

void WsClient::do_write() {
  {
    const std::lock_guard lock(hub_.mutex());
    if (closed_ || !next_message()) {
      writing_ = false;
      return;
    }
  }
  const auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_write(ec); };
  ws_.text(in_flight_is_text_);
  if (in_flight_is_text_) {
    ws_.async_write(boost::asio::buffer(in_flight_text_), done);
    return;
  }
  // MessageData: opcode, u32 subscription id, u64 time (ns), payload; little endian.
  header_[0] = kMessageDataOpcode;
  std::memcpy(header_.data() + 1, &in_flight_.subscription, 4);
  std::memcpy(header_.data() + 5, &in_flight_.time_ns, 8);
  const std::array<boost::asio::const_buffer, 2> buffers{boost::asio::buffer(header_),
                                                         boost::asio::buffer(*in_flight_.payload)};
  ws_.async_write(buffers, done);
}

void WsClient::on_write(beast::error_code ec) {
  in_flight_ = {};
  in_flight_text_.clear();
  if (ec) {
    close();
    return;
  }
  hub_.sent.fetch_add(1);
  do_write();
}

void WsClient::close() {
  {
    const std::lock_guard lock(hub_.mutex());
    closed_ = true;
    drop_pending();
  }
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

}  // namespace omniprof::live
