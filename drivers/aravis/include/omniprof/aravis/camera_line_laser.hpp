// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A laser whose enable (or modulation) input is wired to an output line of the camera:
// switched through the camera's GenICam digital IO features, no extra hardware.
//   strobe: LineSource=ExposureActive while on (light only while the sensor integrates),
//           LineSource=Off while off;
//   level:  LineSource=UserOutputN, UserOutputValue true while on, false while off.
// URI (open_laser): camera-line:Line2[?mode=strobe|level&user_output=UserOutput1]
#include <cstdint>
#include <mutex>
#include <string>

#include "omniprof/aravis/aravis_source.hpp"
#include "omniprof/laser/laser_controller.hpp"

namespace omniprof {

enum class CameraLineMode : std::uint8_t { Strobe, Level };

struct CameraLineLaserConfig {
  std::string line = "Line2";  ///< LineSelector entry the laser is wired to
  CameraLineMode mode = CameraLineMode::Strobe;
  std::string user_output = "UserOutput1";  ///< level mode: the user output driving the line
};

class CameraLineLaser final : public LaserController {
 public:
  /// Makes the line an output and drives it off (checked by reading back); ConfigError keyed
  /// by the GenICam feature when the camera lacks the line or a source this mode needs.
  /// `camera` must outlive the laser.
  CameraLineLaser(AravisSource& camera, CameraLineLaserConfig config);
  ~CameraLineLaser() override;  ///< drives the line off (best effort)
  CameraLineLaser(const CameraLineLaser&) = delete;
  CameraLineLaser& operator=(const CameraLineLaser&) = delete;

  /// "camera-line:Line2 (strobe) on aravis:192.168.10.2"
  std::string describe() const override;
  /// The camera's vendor, model and serial, and the line.
  LaserIdentity identity() override;
  /// Drives the line and verifies the camera reports the drive.
  void set_emission(bool on) override;
  void set_power_mw(double milliwatts) override;  ///< always DeviceError: a line has no power control
  /// emission: the line is driven as for "on" (the camera reports no laser faults).
  LaserStatus status() override;

 private:
  OutputLineDrive drive(bool on) const;
  bool emitting_locked();

  AravisSource& camera_;
  CameraLineLaserConfig config_;
  std::mutex mutex_;
};

/// Registers `camera-line:` with open_laser(); LaserContext::camera must be an AravisSource.
void register_camera_line_laser();

}  // namespace omniprof
