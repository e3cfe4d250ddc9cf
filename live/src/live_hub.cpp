// SPDX-License-Identifier: BSD-3-Clause
#include "live_hub.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "omniprof/core/frame.hpp"
#include "ws_client.hpp"

namespace omniprof::live {

Hub::Hub(std::string name, std::size_t max_clients)
    : name_(std::move(name)), session_id_(fmt::format("{}", monotonic_now_ns())), max_clients_(max_clients) {}

std::uint32_t Hub::add_channel(const LiveChannel& channel) {
  const std::lock_guard lock(mu_);
  channels_.push_back(channel);
  subscribers_.push_back(0);
  const auto id = static_cast<std::uint32_t>(channels_.size());
  const std::string advert = advertise_json({channel}, id);
  for (WsClient* c : clients_) c->queue_control(advert);
  return id;
}

bool Hub::has_subscribers(std::uint32_t channel) const {
  const std::lock_guard lock(mu_);
  return channel >= 1 && channel <= subscribers_.size() && subscribers_[channel - 1] > 0;
}

void Hub::publish(std::uint32_t channel, std::int64_t time_ns,
                  std::shared_ptr<const std::vector<std::uint8_t>> payload) {
  const std::lock_guard lock(mu_);
  ++published_;
  if (channel == 0 || channel > subscribers_.size() || subscribers_[channel - 1] == 0) return;
  for (WsClient* c : clients_) {
    if (const Subscription* s = c->find_subscription(channel)) {
      if (c->offer(channel, {payload, time_ns, s->id})) ++replaced_;
    }
  }
}

bool Hub::full() const {
  const std::lock_guard lock(mu_);
  return clients_.size() >= max_clients_;
}

void Hub::attach(WsClient& client) {
  const std::lock_guard lock(mu_);
  clients_.push_back(&client);
  ++accepted_;
  client.set_attached();
  client.queue_control(server_info_json(name_, session_id_));
  if (!channels_.empty()) client.queue_control(advertise_json(channels_, 1));
}

void Hub::detach(WsClient& client) noexcept {
  const std::lock_guard lock(mu_);
  client.drop_pending();
  clients_.erase(std::remove(clients_.begin(), clients_.end(), &client), clients_.end());
}

std::size_t Hub::channel_count() const { return channels_.size(); }

LiveServerCounters Hub::counters() const {
  const std::lock_guard lock(mu_);
  LiveServerCounters c;
  c.clients = clients_.size();
  c.accepted = accepted_;
  c.published = published_;
  c.replaced = replaced_;
  c.sent = sent.load();
  c.protocol_errors = protocol_errors.load();
  return c;
}

}  // namespace omniprof::live
