// SPDX-License-Identifier: BSD-3-Clause
#include "foxglove_messages.hpp"

#include <nlohmann/json.hpp>

namespace omniprof::live {
namespace {

bool is_u32(const nlohmann::json& v) {
  return v.is_number_unsigned() && v.get<std::uint64_t>() <= 0xffffffffU;
}

void parse_subscribe(const nlohmann::json& doc, ClientRequest& out) {
  const auto it = doc.find("subscriptions");
  if (it == doc.end() || !it->is_array()) {
    out.error = "subscribe: \"subscriptions\" must be an array";
    return;
  }
  for (const auto& s : *it) {
    if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !is_u32(s["id"]) ||
        !is_u32(s["channelId"])) {
      out.error = "subscribe: each subscription needs unsigned \"id\" and \"channelId\"";
      return;
    }
    out.subscribe.push_back({s["id"].get<std::uint32_t>(), s["channelId"].get<std::uint32_t>()});
  }
}

void parse_unsubscribe(const nlohmann::json& doc, ClientRequest& out) {
  const auto it = doc.find("subscriptionIds");
  if (it == doc.end() || !it->is_array()) {
    out.error = "unsubscribe: \"subscriptionIds\" must be an array";
    return;
  }
  for (const auto& id : *it) {
    if (!is_u32(id)) {
      out.error = "unsubscribe: subscription ids are unsigned integers";
      return;
    }
    out.unsubscribe.push_back(id.get<std::uint32_t>());
  }
}

}  // namespace

std::string server_info_json(const std::string& name, const std::string& session_id) {
  return nlohmann::json{{"op", "serverInfo"},
                        {"name", name},
                        {"capabilities", nlohmann::json::array()},
                        {"supportedEncodings", nlohmann::json::array()},
                        {"metadata", nlohmann::json::object()},
                        {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<LiveChannel>& channels, std::uint32_t first_id) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const LiveChannel& c = channels[i];
    list.push_back({{"id", first_id + i},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return nlohmann::json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status_json(StatusLevel level, const std::string& message) {
  return nlohmann::json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

ClientRequest parse_client_message(const std::string& text) {
  ClientRequest out;
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    out.error = "client message is not a JSON object";
    return out;
  }
  const auto op = doc.find("op");
  if (op == doc.end() || !op->is_string()) {
    out.error = "client message has no \"op\"";
  } else if (*op == "subscribe") {
    parse_subscribe(doc, out);
  } else if (*op == "unsubscribe") {
    parse_unsubscribe(doc, out);
  } else {
    out.error = "unsupported op \"" + op->get<std::string>() + "\"";
  }
  return out;
}

}  // namespace omniprof::live
