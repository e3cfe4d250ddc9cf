// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A source's exposure as something a controller can set (docs/capture.md, "Exposure
// control"): the camera driver writes it through GenICam, the virtual sensor renders
// with it. Gain is in decibels, as SFNC's `Gain`.
#include <cmath>

namespace omniprof {

struct ExposureSetting {
  double exposure_us = 0;  ///< integration time, microseconds; 0: unknown
  double gain_db = 0;      ///< analogue gain, dB (a factor of 10^(gain_db / 20) on the signal)
};

/// What a source can take. `max_us` is already capped by the frame period where the source
/// knows its frame rate (exposure cannot last longer than one frame).
struct ExposureLimits {
  double min_us = 1;
  double max_us = 1e6;
  double min_gain_db = 0;
  double max_gain_db = 0;
};

/// The signal factor of a setting: exposure times the gain as a linear factor.
inline double exposure_brightness(const ExposureSetting& s) {
  return s.exposure_us * std::pow(10.0, s.gain_db / 20.0);
}

/// Implemented by sources whose exposure can change while streaming. Called from the thread
/// that calls FrameSource::next(); frames fetched after apply() returned carry the new
/// setting in FrameInfo::exposure_us / gain_db.
class ExposureActuator {
 public:
  virtual ExposureLimits exposure_limits() const = 0;
  /// Writes the setting (clamped to the limits) and returns what the device accepted.
  /// Throws DeviceError when the device refuses.
  virtual ExposureSetting apply_exposure(const ExposureSetting& wanted) = 0;

 protected:
  ~ExposureActuator() = default;
};

}  // namespace omniprof
