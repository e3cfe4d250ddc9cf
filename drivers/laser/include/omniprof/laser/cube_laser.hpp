// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Coherent CUBE command set over RS-232: `?TOKEN` queries answered `TOKEN=value`,
// `TOKEN=value` settings acknowledged by one line (docs/lasers.md).
#include <mutex>
#include <string>

#include "omniprof/laser/laser_controller.hpp"
#include "omniprof/laser/serial_laser_config.hpp"

namespace omniprof {

class CubeLaser final : public LaserController {
 public:
  /// Opens the port, switches echo and prompt off (`E=0`, `>=0`) and reads the
  /// head id; throws DeviceError when nothing CUBE-like answers.
  explicit CubeLaser(SerialLaserConfig config);

  std::string describe() const override;
  LaserIdentity identity() override;
  void set_emission(bool on) override;
  void set_power_mw(double milliwatts) override;
  LaserStatus status() override;

 private:
  std::string query_locked(const std::string& token);
  void set_locked(const std::string& token, const std::string& value);
  LaserStatus status_locked();

  SerialLaserConfig config_;
  std::mutex mutex_;
  SerialLine line_;
  std::string head_id_;
};

}  // namespace omniprof
