// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/aravis/aravis_config.hpp"

#include "config_reader.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

const std::vector<std::string_view> kOptions = {
    "pixel_format",       "width",        "height",           "offset_x",         "offset_y",
    "exposure_us",        "gain",         "frame_rate",       "trigger",          "trigger_source",
    "trigger_activation", "strobe_line",  "packet_size",      "socket_buffer",    "packet_resend",
    "packet_socket",      "buffer_count", "reconnect_min_ms", "reconnect_max_ms", "sensor"};

constexpr IntRange kPixels{0, 65535};

template <class T, class Read>
void read_optional(const ConfigNode& o, std::string_view name, std::optional<T>& out, Read read) {
  if (const auto node = o.find(name)) out = read(*node);
}

void read_geometry(const ConfigNode& o, AravisConfig& c) {
  o.read("width", c.width, kPixels);
  o.read("height", c.height, kPixels);
  const auto pixels = [](const ConfigNode& n) { return static_cast<int>(n.integer(kPixels)); };
  read_optional(o, "offset_x", c.offset_x, pixels);
  read_optional(o, "offset_y", c.offset_y, pixels);
}

void read_exposure(const ConfigNode& o, AravisConfig& c) {
  read_optional(o, "exposure_us", c.exposure_us, [](const ConfigNode& n) { return n.number({0.0}); });
  read_optional(o, "gain", c.gain, [](const ConfigNode& n) { return n.number({-1e9, 1e9}); });
  read_optional(o, "frame_rate", c.frame_rate, [](const ConfigNode& n) { return n.number({1e-3}); });
  if (const auto trigger = o.find("trigger")) c.trigger = parse_trigger_mode(trigger->string());
  o.read("trigger_source", c.trigger_source);
  o.read("trigger_activation", c.trigger_activation);
  o.read("strobe_line", c.strobe_line);
}

void read_transport(const ConfigNode& o, AravisConfig& c) {
  o.read("packet_size", c.packet_size, kPixels);
  o.read("socket_buffer", c.socket_buffer, {0, 1 << 30});
  o.read("packet_resend", c.packet_resend);
  o.read("packet_socket", c.packet_socket);
  o.read("buffer_count", c.buffer_count, {2, 4096});
  const auto ms = [](const ConfigNode& n) { return std::chrono::milliseconds(n.integer({1, 600000})); };
  if (const auto n = o.find("reconnect_min_ms")) c.reconnect_min = ms(*n);
  if (const auto n = o.find("reconnect_max_ms")) c.reconnect_max = ms(*n);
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
    case TriggerMode::FreeRun:
      return "free-run";
    case TriggerMode::Software:
      return "software";
    case TriggerMode::Hardware:
      return "hardware";
  }
  return "free-run";
}

AravisConfig aravis_config_from_options(const std::string& device, const SourceOptions& options) {
  const nlohmann::json doc = ConfigNode::options_document(options);
  const ConfigNode o(doc, "", ConfigNode::Scalars::Text);
  o.expect_keys(kOptions, "aravis: option");
  AravisConfig c;
  c.device = device;
  o.read("pixel_format", c.pixel_format);
  read_geometry(o, c);
  read_exposure(o, c);
  read_transport(o, c);
  if (const auto sensor = o.find("sensor")) c.sensor_file = sensor->string();
  if (c.reconnect_max < c.reconnect_min) throw ConfigError("reconnect_max_ms", "is below reconnect_min_ms");
  if (c.device.empty()) throw ConfigError("source", "aravis: needs a device id, serial number or IP address");
  return c;
}

}  // namespace omniprof
