// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/usb_enable_laser.hpp"

#include <fmt/format.h>

#include "omniprof/core/errors.hpp"

namespace omniprof {

UsbEnableLaser::UsbEnableLaser(UsbEnableLaserConfig config)
    : config_(std::move(config)), board_(config_.board) {
  if (config_.enable_line < 0 || config_.enable_line >= board_.info().outputs) {
    throw ConfigError("line", fmt::format("{}: output {} does not exist (the board has {})",
                                          board_.describe(), config_.enable_line, board_.info().outputs));
  }
  if (config_.interlock_line >= board_.info().inputs) {
    throw ConfigError("interlock",
                      fmt::format("{}: input {} does not exist (the board has {})", board_.describe(),
                                  config_.interlock_line, board_.info().inputs));
  }
  set_emission(false);
}

std::string UsbEnableLaser::describe() const {
  return fmt::format("{} line {}", board_.describe(), config_.enable_line);
}

LaserIdentity UsbEnableLaser::identity() {
  return {fmt::format("OmniProf USB IO board v{} ({} outputs, {} inputs)", board_.info().version,
                      board_.info().outputs, board_.info().inputs),
          board_.serial(),
          {}};
}

LaserStatus UsbEnableLaser::status() {
  const std::lock_guard lock(mutex_);
  return status_locked();
}

LaserStatus UsbEnableLaser::status_locked() {
  const usb_io::IoState io = board_.read_state();
  LaserStatus s;
  s.emission = (io.outputs >> config_.enable_line) & 1U;
  if (config_.interlock_line >= 0) s.interlock_open = ((io.inputs >> config_.interlock_line) & 1U) == 0;
  return s;
}

void UsbEnableLaser::set_emission(bool on) {
  const std::lock_guard lock(mutex_);
  if (on && status_locked().interlock_open)
    throw DeviceError(describe() + ": refusing to switch on, interlock open");
  const auto bit = static_cast<std::uint16_t>(1U << config_.enable_line);
  board_.set_outputs(bit, on ? bit : 0);
  if (status_locked().emission != on) {
    throw DeviceError(fmt::format("{}: output did not switch {}", describe(), on ? "on" : "off"));
  }
}

void UsbEnableLaser::set_power_mw(double) {
  throw DeviceError(describe() + ": an enable line has no power control; set the power on the laser itself");
}

}  // namespace omniprof
