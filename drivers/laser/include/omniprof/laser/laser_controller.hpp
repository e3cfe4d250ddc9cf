// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One laser (or several driven as one): emission, power, health, identity.
// Backends: Coherent CUBE and OBIS over a serial line, an enable line on a USB
// IO board, a camera output line (drivers/aravis).
#include <cstdint>
#include <optional>
#include <string>

namespace omniprof {

struct LaserIdentity {
  std::string model;     ///< what the device calls itself (*IDN?, ?HID, board info)
  std::string serial;    ///< serial or head id where reported, else empty
  std::string firmware;  ///< where reported, else empty
};

struct LaserStatus {
  bool emission = false;                ///< light is (or may be) out
  std::optional<double> power_mw;       ///< measured output, where reported
  std::optional<double> setpoint_mw;    ///< commanded output, where reported
  bool fault = false;                   ///< the device reports a fault
  bool interlock_open = false;          ///< the interlock forbids emission
  std::uint32_t fault_code = 0;         ///< device-specific fault word, 0 = none
  std::optional<double> temperature_c;  ///< base plate / head, where reported
};

/// Every call is serialised inside the controller, so a shutdown path may call
/// switch_off() from another thread while the acquisition thread polls status().
/// Control-path failures throw DeviceError (DeviceLostError once the device is gone).
class LaserController {
 public:
  virtual ~LaserController() = default;

  /// "cube:/dev/ttyUSB0", "usb:1209:4f50 line 0".
  virtual std::string describe() const = 0;
  virtual LaserIdentity identity() = 0;
  /// Switches emission and verifies that the device took it; refuses to switch
  /// on while the device reports a fault or an open interlock.
  virtual void set_emission(bool on) = 0;
  /// Throws DeviceError when the backend has no power control.
  virtual void set_power_mw(double milliwatts) = 0;
  virtual LaserStatus status() = 0;

  /// Exit-path switch-off: never throws; true when the device confirmed.
  virtual bool switch_off() noexcept {
    try {
      set_emission(false);
      return true;
    } catch (...) {
      return false;
    }
  }
};

}  // namespace omniprof
