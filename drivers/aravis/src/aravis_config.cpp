#include "omniprof/aravis/aravis_config.hpp"

#include <charconv>
#include <cmath>
#include <functional>
#include <map>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

long long parse_int(const std::string& key, const std::string& text, long long lo, long long hi) {
  long long v = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end) throw ConfigError(key, "'" + text + "' is not an integer");
  if (v < lo || v > hi) {
    throw ConfigError(key, text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

double parse_double(const std::string& key, const std::string& text, double lo) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) throw ConfigError(key, "'" + text + "' is not a number");
  if (v < lo) throw ConfigError(key, text + " is below " + std::to_string(lo));
  return v;
}

bool parse_bool(const std::string& key, const std::string& text) {
  if (text == "1" || text == "true" || text == "on" || text == "yes") return true;
  if (text == "0" || text == "false" || text == "off" || text == "no") return false;
  throw ConfigError(key, "'" + text + "' is not a boolean (true/false)");
}

}  // namespace

TriggerMode parse_trigger_mode(const std::string& name) {
  if (name == "free-run") return TriggerMode::FreeRun;
  if (name == "software") return TriggerMode::Software;
  if (name == "hardware") return TriggerMode::Hardware;
  throw ConfigError("trigger", "'" + name + "' is not a trigger mode (free-run, software, hardware)");
}

std::string to_string(TriggerMode mode) {
  switch (mode) {
    case TriggerMode::FreeRun: return "free-run";
    case TriggerMode::Software: return "software";
    case TriggerMode::Hardware: return "hardware";
  }
  return "free-run";
}

AravisConfig aravis_config_from_options(const std::string& device, const SourceOptions& options) {
  AravisConfig c;
  c.device = device;
  using Setter = std::function<void(const std::string& key, const std::string& value)>;
  const std::map<std::string, Setter> setters = {
      {"pixel_format", [&](auto&, auto& v) { c.pixel_format = v; }},
      {"width", [&](auto& k, auto& v) { c.width = static_cast<int>(parse_int(k, v, 0, 65535)); }},
      {"height", [&](auto& k, auto& v) { c.height = static_cast<int>(parse_int(k, v, 0, 65535)); }},
      {"offset_x", [&](auto& k, auto& v) { c.offset_x = static_cast<int>(parse_int(k, v, 0, 65535)); }},
      {"offset_y", [&](auto& k, auto& v) { c.offset_y = static_cast<int>(parse_int(k, v, 0, 65535)); }},
      {"exposure_us", [&](auto& k, auto& v) { c.exposure_us = parse_double(k, v, 0.0); }},
      {"gain", [&](auto& k, auto& v) { c.gain = parse_double(k, v, -1e9); }},
      {"frame_rate", [&](auto& k, auto& v) { c.frame_rate = parse_double(k, v, 1e-3); }},
      {"trigger", [&](auto&, auto& v) { c.trigger = parse_trigger_mode(v); }},
      {"trigger_source", [&](auto&, auto& v) { c.trigger_source = v; }},
      {"trigger_activation", [&](auto&, auto& v) { c.trigger_activation = v; }},
      {"strobe_line", [&](auto&, auto& v) { c.strobe_line = v; }},
      {"packet_size", [&](auto& k, auto& v) { c.packet_size = static_cast<int>(parse_int(k, v, 0, 65535)); }},
      {"socket_buffer", [&](auto& k, auto& v) { c.socket_buffer = static_cast<int>(parse_int(k, v, 0, 1LL << 30)); }},
      {"packet_resend", [&](auto& k, auto& v) { c.packet_resend = parse_bool(k, v); }},
      {"packet_socket", [&](auto& k, auto& v) { c.packet_socket = parse_bool(k, v); }},
      {"buffer_count", [&](auto& k, auto& v) { c.buffer_count = static_cast<int>(parse_int(k, v, 2, 4096)); }},
      {"reconnect_min_ms",
       [&](auto& k, auto& v) { c.reconnect_min = std::chrono::milliseconds(parse_int(k, v, 1, 600000)); }},
      {"reconnect_max_ms",
       [&](auto& k, auto& v) { c.reconnect_max = std::chrono::milliseconds(parse_int(k, v, 1, 600000)); }},
      {"sensor", [&](auto&, auto& v) { c.sensor_file = v; }},
  };
  for (const auto& [key, value] : options) {
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::string known;
      for (const auto& [name, s] : setters) known += (known.empty() ? "" : ", ") + name;
      throw ConfigError(key, "unknown aravis option (known: " + known + ")");
    }
    it->second(key, value);
  }
  if (c.reconnect_max < c.reconnect_min) throw ConfigError("reconnect_max_ms", "is below reconnect_min_ms");
  if (c.device.empty()) throw ConfigError("source", "aravis: needs a device id, serial number or IP address");
  return c;
}

}  // namespace omniprof
