// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/open_laser.hpp"

#include <charconv>
#include <map>
#include <mutex>

#include "omniprof/core/errors.hpp"
#include "omniprof/laser/cube_laser.hpp"
#include "omniprof/laser/obis_laser.hpp"
#include "omniprof/laser/usb_enable_laser.hpp"

namespace omniprof {
namespace {

long option_integer(const Uri& uri, const std::string& key, long fallback, long low, long high) {
  const auto it = uri.options.find(key);
  if (it == uri.options.end()) return fallback;
  long value = 0;
  const auto& text = it->second;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  const std::string allowed = "[" + std::to_string(low) + ", " + std::to_string(high) + "]";
  const bool whole = end == text.data() + text.size() && !text.empty();
  if (whole && (ec == std::errc::result_out_of_range || (ec == std::errc() && (value < low || value > high))))
    throw ConfigError("laser." + key, text + " is out of range: allowed " + allowed);
  if (ec != std::errc() || !whole)
    throw ConfigError("laser." + key, "'" + text + "' is not an integer in " + allowed);
  return value;
}

std::string option_text(const Uri& uri, const std::string& key, const std::string& fallback) {
  const auto it = uri.options.find(key);
  return it == uri.options.end() ? fallback : it->second;
}

std::unique_ptr<LaserController> open_serial(const Uri& uri, const LaserContext&) {
  if (uri.target.empty())
    throw ConfigError("laser", "serial: needs a device path (serial:/dev/ttyUSB0?protocol=cube)");
  expect_options(uri, {"protocol", "baud", "stop_bits", "parity", "flow", "timeout_ms", "power_mw"}, "laser");
  const std::string protocol = option_text(uri, "protocol", "");
  if (protocol != "cube" && protocol != "obis") {
    throw ConfigError("laser.protocol", "'" + protocol + "': use protocol=cube or protocol=obis");
  }
  SerialLaserConfig config;
  config.line.path = uri.target;
  config.line.baud =
      static_cast<unsigned>(option_integer(uri, "baud", protocol == "cube" ? 19200 : 9600, 50, 4000000));
  config.line.stop_bits = static_cast<unsigned>(option_integer(uri, "stop_bits", 1, 1, 2));
  const std::string parity = option_text(uri, "parity", "none");
  if (parity == "none")
    config.line.parity = Parity::None;
  else if (parity == "odd")
    config.line.parity = Parity::Odd;
  else if (parity == "even")
    config.line.parity = Parity::Even;
  else
    throw ConfigError("laser.parity", "'" + parity + "': use none, odd or even");
  const std::string flow = option_text(uri, "flow", "none");
  if (flow == "none")
    config.line.flow = FlowControl::None;
  else if (flow == "software")
    config.line.flow = FlowControl::Software;
  else if (flow == "hardware")
    config.line.flow = FlowControl::Hardware;
  else
    throw ConfigError("laser.flow", "'" + flow + "': use none, software or hardware");
  config.timeout = std::chrono::milliseconds(option_integer(uri, "timeout_ms", 1000, 1, 60000));
  std::unique_ptr<LaserController> laser;
  if (protocol == "cube") {
    laser = std::make_unique<CubeLaser>(config);
  } else {
    laser = std::make_unique<ObisLaser>(config);
  }
  if (const long power = option_integer(uri, "power_mw", -1, 0, 100000); power >= 0) {
    laser->set_power_mw(static_cast<double>(power));
  }
  return laser;
}

std::unique_ptr<LaserController> open_usb(const Uri& uri, const LaserContext&) {
  expect_options(uri, {"serial", "line", "interlock"}, "laser");
  UsbEnableLaserConfig config;
  const auto [vid, pid] = parse_usb_ids(uri.target, "laser");
  config.board.vendor_id = vid;
  config.board.product_id = pid;
  config.board.serial = option_text(uri, "serial", "");
  config.enable_line = static_cast<int>(option_integer(uri, "line", 0, 0, usb_io::kMaxLines - 1));
  config.interlock_line = static_cast<int>(option_integer(uri, "interlock", -1, -1, usb_io::kMaxLines - 1));
  return std::make_unique<UsbEnableLaser>(config);
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, LaserFactory> factories{{"serial", open_serial}, {"usb", open_usb}};
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

bool register_laser_scheme(const std::string& scheme, LaserFactory factory) {
  auto& r = registry();
  const std::lock_guard lock(r.mutex);
  r.factories[scheme] = std::move(factory);
  return true;
}

std::unique_ptr<LaserController> open_laser(const std::string& text, const LaserContext& context) {
  const Uri uri = parse_uri(text, "laser");
  LaserFactory factory;
  {
    auto& r = registry();
    const std::lock_guard lock(r.mutex);
    const auto it = r.factories.find(uri.scheme);
    if (it == r.factories.end()) {
      std::string known;
      for (const auto& [name, f] : r.factories) known += (known.empty() ? "" : ", ") + name + ":";
      throw ConfigError("laser", "unknown laser scheme '" + uri.scheme + ":' (known: " + known + ")");
    }
    factory = it->second;
  }
  return factory(uri, context);
}

}  // namespace omniprof
