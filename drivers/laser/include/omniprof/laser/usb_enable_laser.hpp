// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A laser whose enable input is wired to an output of a USB IO board, with an
// optional board input reading the interlock loop. No power control.
#include <mutex>

#include "omniprof/laser/laser_controller.hpp"
#include "omniprof/laser/usb_io_board.hpp"

namespace omniprof {

struct UsbEnableLaserConfig {
  UsbIoBoardConfig board;
  int enable_line = 0;      ///< output driven high for emission
  int interlock_line = -1;  ///< input that is high while the interlock is closed; -1: none wired
};

class UsbEnableLaser final : public LaserController {
 public:
  /// Opens the board, checks the lines exist and drives the enable line low.
  explicit UsbEnableLaser(UsbEnableLaserConfig config);

  std::string describe() const override;
  LaserIdentity identity() override;
  void set_emission(bool on) override;
  void set_power_mw(double milliwatts) override;  ///< always DeviceError
  LaserStatus status() override;

 private:
  LaserStatus status_locked();

  UsbEnableLaserConfig config_;
  std::mutex mutex_;
  UsbIoBoard board_;
};

}  // namespace omniprof
