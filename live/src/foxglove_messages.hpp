// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The JSON side of the Foxglove WebSocket protocol v1 (spec: github.com/foxglove/ws-protocol,
// docs/spec.md): what the server sends, and the client requests it understands.
#include <cstdint>
#include <string>
#include <vector>

#include "omniprof/live/live_server.hpp"

namespace omniprof::live {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::uint8_t kMessageDataOpcode = 0x01;

enum class StatusLevel : int { Info = 0, Warning = 1, Error = 2 };

std::string server_info_json(const std::string& name, const std::string& session_id);
std::string advertise_json(const std::vector<LiveChannel>& channels, std::uint32_t first_id);
std::string status_json(StatusLevel level, const std::string& message);

struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel = 0;
};

/// A client's text message: subscriptions to add and to remove, or `error` saying what is wrong.
struct ClientRequest {
  std::vector<Subscription> subscribe;
  std::vector<std::uint32_t> unsubscribe;
  std::string error;
};

/// Never throws: malformed JSON, an unknown op or a bad field ends up in `error`.
ClientRequest parse_client_message(const std::string& text);

}  // namespace omniprof::live
