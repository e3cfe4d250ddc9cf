// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Coherent OBIS SCPI command set over a serial line (RS-232 or the USB virtual
// COM port): every command ends with `OK` or `ERR-nnn` (docs/lasers.md).
#include <mutex>
#include <string>

#include "omniprof/laser/laser_controller.hpp"
#include "omniprof/laser/serial_laser_config.hpp"

namespace omniprof {

/// Bits of `SYST:STAT?` and `SYST:FAUL?` this backend interprets.
namespace obis_bits {
inline constexpr std::uint32_t kStatusFault = 0x00000001;
inline constexpr std::uint32_t kStatusEmission = 0x00000002;
inline constexpr std::uint32_t kStatusInterlockOpen = 0x04000000;  ///< controller interlock
}  // namespace obis_bits

class ObisLaser final : public LaserController {
 public:
  /// Opens the port, asks for handshaking on and the prompt off, reads `*IDN?`;
  /// throws DeviceError when nothing OBIS-like answers.
  explicit ObisLaser(SerialLaserConfig config);

  std::string describe() const override;
  LaserIdentity identity() override;
  void set_emission(bool on) override;
  void set_power_mw(double milliwatts) override;
  LaserStatus status() override;

 private:
  std::string query_locked(const std::string& command);
  void command_locked(const std::string& command);
  std::string read_reply_line(const std::string& command);
  LaserStatus status_locked();

  SerialLaserConfig config_;
  std::mutex mutex_;
  SerialLine line_;
  LaserIdentity identity_;
};

}  // namespace omniprof
