// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/cube_laser.hpp"

#include <fmt/format.h>

#include <cmath>

#include "omniprof/core/errors.hpp"
#include "reply_number.hpp"

namespace omniprof {
namespace {

// Lines tolerated before the expected reply while the session is being set up:
// the echo and prompt of a device that still has them on.
constexpr int kOpenLinesToSkip = 4;

}  // namespace

CubeLaser::CubeLaser(SerialLaserConfig config) : config_(std::move(config)), line_(config_.line) {
  const std::lock_guard lock(mutex_);
  line_.discard_input();
  // Echo and prompt off first: every later command then yields exactly one line.
  for (const char* setting : {"E=0\r", ">=0\r"}) {
    line_.write(setting, config_.timeout);
    line_.read_line(config_.timeout);
  }
  line_.write("?HID\r", config_.timeout);
  for (int i = 0; i <= kOpenLinesToSkip; ++i) {
    const LineResult reply = line_.read_line(config_.timeout);
    if (reply.status == LineStatus::Timeout) break;
    if (reply.status == LineStatus::Line && reply.text.rfind("HID=", 0) == 0) {
      head_id_ = std::string(detail::trim(std::string_view(reply.text).substr(4)));
      return;
    }
  }
  throw DeviceError(describe() + ": no CUBE answered '?HID' (check the port, baud " +
                    std::to_string(config_.line.baud) + " and cable)");
}

std::string CubeLaser::describe() const { return "cube:" + config_.line.path; }

std::string CubeLaser::query_locked(const std::string& token) {
  line_.write("?" + token + "\r", config_.timeout);
  const LineResult reply = line_.read_line(config_.timeout);
  if (reply.status == LineStatus::Timeout) {
    line_.discard_input();
    throw DeviceError(
        fmt::format("{}: no reply to '?{}' within {} ms", describe(), token, config_.timeout.count()));
  }
  const std::string prefix = token + "=";
  if (reply.status != LineStatus::Line || reply.text.rfind(prefix, 0) != 0) {
    line_.discard_input();  // resynchronise: the next command starts clean
    throw DeviceError(fmt::format("{}: malformed reply '{}' to '?{}'", describe(),
                                  reply.status == LineStatus::Line ? reply.text : "<oversized line>", token));
  }
  return std::string(detail::trim(std::string_view(reply.text).substr(prefix.size())));
}

void CubeLaser::set_locked(const std::string& token, const std::string& value) {
  line_.write(token + "=" + value + "\r", config_.timeout);
  const LineResult ack = line_.read_line(config_.timeout);
  if (ack.status == LineStatus::Timeout) {
    line_.discard_input();
    throw DeviceError(fmt::format("{}: no reply to '{}={}' within {} ms", describe(), token, value,
                                  config_.timeout.count()));
  }
  if (ack.status != LineStatus::Line || ack.text.rfind("Invalid", 0) == 0 || ack.text.rfind("ERR", 0) == 0) {
    line_.discard_input();
    throw DeviceError(fmt::format("{}: '{}={}' refused: '{}'", describe(), token, value, ack.text));
  }
}

LaserIdentity CubeLaser::identity() {
  const std::lock_guard lock(mutex_);
  return {"Coherent CUBE", head_id_, {}};
}

LaserStatus CubeLaser::status_locked() {
  LaserStatus s;
  auto number = [&](const std::string& token) {
    const std::string text = query_locked(token);
    const auto value = detail::number_with_unit(text);
    if (!value)
      throw DeviceError(fmt::format("{}: malformed reply '{}={}' (not a number)", describe(), token, text));
    return *value;
  };
  s.emission = number("L") != 0.0;
  s.power_mw = number("P");
  s.setpoint_mw = number("SP");
  const double fault = number("F");
  if (fault < 0 || fault > 4294967295.0 || fault != std::floor(fault)) {
    throw DeviceError(fmt::format("{}: malformed reply 'F={}' (not a fault code)", describe(), fault));
  }
  s.fault_code = static_cast<std::uint32_t>(fault);
  s.fault = s.fault_code != 0;
  s.interlock_open = number("INT") == 0.0;
  s.temperature_c = number("BT");
  return s;
}

LaserStatus CubeLaser::status() {
  const std::lock_guard lock(mutex_);
  return status_locked();
}

void CubeLaser::set_emission(bool on) {
  const std::lock_guard lock(mutex_);
  if (on) {
    const LaserStatus before = status_locked();
    if (before.fault)
      throw DeviceError(
          fmt::format("{}: refusing to switch on, fault code {}", describe(), before.fault_code));
    if (before.interlock_open) throw DeviceError(describe() + ": refusing to switch on, interlock open");
  }
  set_locked("L", on ? "1" : "0");
  const std::string state = query_locked("L");
  if (state != (on ? "1" : "0")) {
    throw DeviceError(
        fmt::format("{}: asked for L={} but the laser reports L={}", describe(), on ? 1 : 0, state));
  }
}

void CubeLaser::set_power_mw(double milliwatts) {
  if (!(milliwatts >= 0.0) || milliwatts > 1e5)
    throw ConfigError("power_mw", "must be between 0 and 100000 mW");
  const std::lock_guard lock(mutex_);
  set_locked("P", fmt::format("{:.2f}", milliwatts));
}

}  // namespace omniprof
