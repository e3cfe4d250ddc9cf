// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/open_odometry.hpp"

#include <charconv>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/uri.hpp"
#include "omniprof/odometry/csv_odometry_source.hpp"
#include "omniprof/odometry/serial_encoder_source.hpp"
#include "omniprof/odometry/tcp_pose_client.hpp"
#include "omniprof/odometry/udp_pose_listener.hpp"

namespace omniprof {
namespace {

double option_number(const Uri& uri, const std::string& key, double fallback) {
  const auto it = uri.options.find(key);
  if (it == uri.options.end()) return fallback;
  double v = 0;
  const auto& t = it->second;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) {
    throw ConfigError("odometry." + key, "'" + t + "' is not a number");
  }
  return v;
}

// "host:port" (IPv6 in brackets) -> parts; the port is required.
std::pair<std::string, std::uint16_t> host_port(const std::string& target, const std::string& scheme) {
  std::string rest = target.starts_with("//") ? target.substr(2) : target;
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) throw ConfigError("odometry", scheme + "://" + rest + " needs a port");
  std::string host = rest.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  unsigned port = 0;
  const std::string p = rest.substr(colon + 1);
  const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), port);
  if (p.empty() || ec != std::errc() || end != p.data() + p.size() || port > 65535) {
    throw ConfigError("odometry", "'" + p + "' is not a port number");
  }
  return {host, static_cast<std::uint16_t>(port)};
}

}  // namespace

std::unique_ptr<OdometrySource> open_odometry(const std::string& text, OdometryConfig config) {
  const Uri uri = parse_uri(text, "odometry");
  std::vector<std::string_view> known = {"format", "clock", "sync_ms", "max_gap_ms", "capacity"};
  if (uri.scheme == "serial") known.insert(known.end(), {"baud", "mm_per_tick", "axis"});
  expect_options(uri, known, "odometry");
  if (const auto it = uri.options.find("format"); it != uri.options.end()) {
    if (it->second == "line")
      config.format = PoseWireFormat::Line;
    else if (it->second == "binary")
      config.format = PoseWireFormat::Binary;
    else
      throw ConfigError("odometry.format", "'" + it->second + "': use line or binary");
  }
  if (const auto it = uri.options.find("clock"); it != uri.options.end()) {
    if (it->second == "estimate")
      config.clock_mode = ClockMode::Estimate;
    else if (it->second == "host")
      config.clock_mode = ClockMode::Host;
    else
      throw ConfigError("odometry.clock", "'" + it->second + "': use estimate or host");
  }
  const double ms = 1e6;
  config.buffer.sync_threshold_ns = static_cast<std::int64_t>(
      option_number(uri, "sync_ms", static_cast<double>(config.buffer.sync_threshold_ns) / ms) * ms);
  config.buffer.max_gap_ns = static_cast<std::int64_t>(
      option_number(uri, "max_gap_ms", static_cast<double>(config.buffer.max_gap_ns) / ms) * ms);
  const double capacity = option_number(uri, "capacity", static_cast<double>(config.buffer.capacity));
  if (capacity < 2 || capacity > 1e7)
    throw ConfigError("odometry.capacity", "must be between 2 and 10000000");
  config.buffer.capacity = static_cast<std::size_t>(capacity);

  if (uri.scheme == "tcp") {
    auto [host, port] = host_port(uri.target, "tcp");
    if (host.empty()) throw ConfigError("odometry", "tcp:// needs a host (tcp://127.0.0.1:5000)");
    return std::make_unique<TcpPoseClient>(host, port, config);
  }
  if (uri.scheme == "udp") {
    auto [host, port] = host_port(uri.target, "udp");
    return std::make_unique<UdpPoseListener>(host.empty() ? "127.0.0.1" : host, port, config);
  }
  if (uri.scheme == "serial") {
    SerialEncoderConfig encoder;
    encoder.line.path = uri.target;
    if (encoder.line.path.empty()) throw ConfigError("odometry", "serial: needs a device path");
    const double baud = option_number(uri, "baud", 115200);
    if (baud < 50 || baud > 4e6) throw ConfigError("odometry.baud", "must be between 50 and 4000000");
    encoder.line.baud = static_cast<unsigned>(baud);
    encoder.mm_per_tick = option_number(uri, "mm_per_tick", 0);
    const std::string axis = uri.options.contains("axis") ? uri.options.at("axis") : "x";
    const double sign = axis.starts_with('-') ? -1.0 : 1.0;
    const std::string name = sign < 0 ? axis.substr(1) : axis;
    if (name == "x")
      encoder.axis = sign * Eigen::Vector3d::UnitX();
    else if (name == "y")
      encoder.axis = sign * Eigen::Vector3d::UnitY();
    else if (name == "z")
      encoder.axis = sign * Eigen::Vector3d::UnitZ();
    else
      throw ConfigError("odometry.axis", "'" + axis + "': use x, y, z, -x, -y or -z");
    return std::make_unique<SerialEncoderSource>(encoder, config);
  }
  if (uri.scheme == "csv") {
    if (uri.target.empty()) throw ConfigError("odometry", "csv: needs a file");
    return std::make_unique<CsvOdometrySource>(uri.target, config);
  }
  throw ConfigError("odometry",
                    "unknown odometry scheme '" + uri.scheme + ":' (known: tcp:, udp:, serial:, csv:)");
}

}  // namespace omniprof
