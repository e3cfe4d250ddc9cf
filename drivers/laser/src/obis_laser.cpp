// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/obis_laser.hpp"

#include <fmt/format.h>

#include "omniprof/core/errors.hpp"
#include "reply_number.hpp"

namespace omniprof {

ObisLaser::ObisLaser(SerialLaserConfig config) : config_(std::move(config)), line_(config_.line) {
  const std::lock_guard lock(mutex_);
  line_.discard_input();
  // Handshaking on makes every command end in OK/ERR; the prompt would add a
  // line. A device that had handshaking off may not acknowledge the first
  // command, so a missing reply is tolerated here only.
  for (const char* setting : {"SYST:COMM:HAND ON\r\n", "SYST:COMM:PROM OFF\r\n"}) {
    line_.write(setting, config_.timeout);
    line_.read_line(config_.timeout);
  }
  line_.discard_input();
  std::string idn;
  try {
    idn = query_locked("*IDN?");
  } catch (const DeviceLostError&) {
    throw;
  } catch (const DeviceError& e) {
    throw DeviceError(fmt::format("{}: no OBIS answered '*IDN?' (check the port, baud {}): {}", describe(),
                                  config_.line.baud, e.what()));
  }
  // "Coherent, Inc - OBIS 405nm 100mW - V1.0.1 - Dec 14 2010": vendor - model - firmware - date.
  identity_.model = idn;
  if (const auto first = idn.find(" - "); first != std::string::npos) {
    const auto second = idn.find(" - ", first + 3);
    identity_.model =
        idn.substr(first + 3, second == std::string::npos ? std::string::npos : second - first - 3);
    if (second != std::string::npos) {
      const auto third = idn.find(" - ", second + 3);
      identity_.firmware =
          idn.substr(second + 3, third == std::string::npos ? std::string::npos : third - second - 3);
    }
  }
  try {
    identity_.serial = query_locked("SYST:INF:SNUM?");
  } catch (const DeviceLostError&) {
    throw;
  } catch (const DeviceError&) {
    identity_.serial.clear();  // older firmware: the serial number is optional
  }
}

std::string ObisLaser::describe() const { return "obis:" + config_.line.path; }

std::string ObisLaser::read_reply_line(const std::string& command) {
  const LineResult reply = line_.read_line(config_.timeout);
  if (reply.status == LineStatus::Timeout) {
    line_.discard_input();
    throw DeviceError(
        fmt::format("{}: no reply to '{}' within {} ms", describe(), command, config_.timeout.count()));
  }
  if (reply.status == LineStatus::Oversized) {
    line_.discard_input();
    throw DeviceError(fmt::format("{}: oversized reply to '{}'", describe(), command));
  }
  if (reply.text.rfind("ERR", 0) == 0) {
    throw DeviceError(fmt::format("{}: '{}' answered {}", describe(), command, reply.text));
  }
  return reply.text;
}

std::string ObisLaser::query_locked(const std::string& command) {
  line_.write(command + "\r\n", config_.timeout);
  std::string value = read_reply_line(command);
  if (value == "OK") {
    throw DeviceError(fmt::format("{}: malformed reply to '{}': OK without a value", describe(), command));
  }
  const std::string ok = read_reply_line(command);
  if (ok != "OK") {
    line_.discard_input();
    throw DeviceError(
        fmt::format("{}: malformed reply to '{}': '{}' where OK belongs", describe(), command, ok));
  }
  return value;
}

void ObisLaser::command_locked(const std::string& command) {
  line_.write(command + "\r\n", config_.timeout);
  const std::string ok = read_reply_line(command);
  if (ok != "OK") {
    line_.discard_input();
    throw DeviceError(fmt::format("{}: malformed reply to '{}': '{}'", describe(), command, ok));
  }
}

LaserIdentity ObisLaser::identity() {
  const std::lock_guard lock(mutex_);
  return identity_;
}

LaserStatus ObisLaser::status_locked() {
  auto word = [&](const char* command) {
    const std::string text = query_locked(command);
    const auto value = detail::hex_word(text);
    if (!value)
      throw DeviceError(
          fmt::format("{}: malformed reply '{}' to '{}' (not a hex word)", describe(), text, command));
    return *value;
  };
  auto number = [&](const char* command) {
    const std::string text = query_locked(command);
    const auto value = detail::number_with_unit(text);
    if (!value)
      throw DeviceError(
          fmt::format("{}: malformed reply '{}' to '{}' (not a number)", describe(), text, command));
    return *value;
  };
  LaserStatus s;
  const std::string state = query_locked("SOUR:AM:STAT?");
  if (state != "ON" && state != "OFF") {
    throw DeviceError(fmt::format("{}: malformed reply '{}' to 'SOUR:AM:STAT?'", describe(), state));
  }
  s.emission = state == "ON";
  const std::uint32_t status_word = word("SYST:STAT?");
  s.fault_code = word("SYST:FAUL?");
  s.fault = s.fault_code != 0 || (status_word & obis_bits::kStatusFault) != 0;
  s.interlock_open = (status_word & obis_bits::kStatusInterlockOpen) != 0;
  s.power_mw = number("SOUR:POW:LEV?") * 1e3;
  s.setpoint_mw = number("SOUR:POW:LEV:IMM:AMPL?") * 1e3;
  s.temperature_c = number("SOUR:TEMP:BAS?");
  return s;
}

LaserStatus ObisLaser::status() {
  const std::lock_guard lock(mutex_);
  return status_locked();
}

void ObisLaser::set_emission(bool on) {
  const std::lock_guard lock(mutex_);
  if (on) {
    const LaserStatus before = status_locked();
    if (before.fault) {
      throw DeviceError(
          fmt::format("{}: refusing to switch on, fault word {:08X}", describe(), before.fault_code));
    }
    if (before.interlock_open) throw DeviceError(describe() + ": refusing to switch on, interlock open");
  }
  command_locked(on ? "SOUR:AM:STAT ON" : "SOUR:AM:STAT OFF");
  const std::string state = query_locked("SOUR:AM:STAT?");
  if (state != (on ? "ON" : "OFF")) {
    throw DeviceError(
        fmt::format("{}: asked for {} but the laser reports {}", describe(), on ? "ON" : "OFF", state));
  }
}

void ObisLaser::set_power_mw(double milliwatts) {
  if (!(milliwatts >= 0.0) || milliwatts > 1e5)
    throw ConfigError("power_mw", "must be between 0 and 100000 mW");
  const std::lock_guard lock(mutex_);
  command_locked(fmt::format("SOUR:POW:LEV:IMM:AMPL {:.5f}", milliwatts * 1e-3));
}

}  // namespace omniprof
