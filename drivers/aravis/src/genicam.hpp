// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Writing GenICam features through Aravis and reading back what the camera accepted.
// Every failure names the feature: ConfigError when the camera lacks it or refuses the
// value, DeviceError when the transport fails.
#include <arv.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace omniprof::genicam {

/// Owns a GError and throws DeviceError naming `what` when one was set.
class ErrorSlot {
 public:
  ErrorSlot() = default;
  ErrorSlot(const ErrorSlot&) = delete;
  ErrorSlot& operator=(const ErrorSlot&) = delete;
  ~ErrorSlot() { clear(); }
  GError** out() {
    clear();
    return &error_;
  }
  bool failed() const { return error_ != nullptr; }
  std::string message() const { return error_ != nullptr ? error_->message : ""; }
  void clear() {
    if (error_ != nullptr) g_error_free(error_);
    error_ = nullptr;
  }
  void throw_if_failed(const std::string& what);

 private:
  GError* error_ = nullptr;
};

bool available(ArvCamera* camera, const std::string& feature);
/// Throws ConfigError(feature) when the camera does not offer it.
void require(ArvCamera* camera, const std::string& feature);

/// Sets an enumeration by entry name; throws ConfigError listing the entries on offer.
std::string set_enum(ArvCamera* camera, const std::string& feature, const std::string& value);
std::int64_t set_int(ArvCamera* camera, const std::string& feature, std::int64_t value);
/// Exposure, gain or frame rate through Aravis's own camera calls, which know the vendors'
/// feature names (ExposureTimeAbs, GainRaw, AcquisitionFrameRateAbs, the frame-rate enable...).
struct CameraFloat {
  const char* feature;  ///< the SFNC name errors are keyed by
  const char* legacy;   ///< the older name Aravis falls back to; errors name it on cameras that have only it
  gboolean (*available)(ArvCamera*, GError**);
  gboolean (*auto_available)(ArvCamera*, GError**);  ///< nullptr: no automatic mode
  void (*set_auto)(ArvCamera*, ArvAuto, GError**);   ///< nullptr: no automatic mode
  void (*bounds)(ArvCamera*, double*, double*, GError**);
  void (*set)(ArvCamera*, double, GError**);
  double (*get)(ArvCamera*, GError**);
};
inline constexpr CameraFloat kExposureTime{"ExposureTime",
                                           "ExposureTimeAbs",
                                           arv_camera_is_exposure_time_available,
                                           arv_camera_is_exposure_auto_available,
                                           arv_camera_set_exposure_time_auto,
                                           arv_camera_get_exposure_time_bounds,
                                           arv_camera_set_exposure_time,
                                           arv_camera_get_exposure_time};
inline constexpr CameraFloat kGain{"Gain",
                                   "GainRaw",
                                   arv_camera_is_gain_available,
                                   arv_camera_is_gain_auto_available,
                                   arv_camera_set_gain_auto,
                                   arv_camera_get_gain_bounds,
                                   arv_camera_set_gain,
                                   arv_camera_get_gain};
inline constexpr CameraFloat kFrameRate{"AcquisitionFrameRate",
                                        "AcquisitionFrameRateAbs",
                                        arv_camera_is_frame_rate_available,
                                        nullptr,
                                        nullptr,
                                        arv_camera_get_frame_rate_bounds,
                                        arv_camera_set_frame_rate,
                                        arv_camera_get_frame_rate};
/// Turns the automatic mode off, checks the camera's bounds, sets `value` and returns the
/// read-back (cameras quantise: exposure in line periods, gain in steps). ConfigError keyed by
/// the feature when the camera lacks it or the value is out of range.
double set_float(ArvCamera* camera, const CameraFloat& setting, double value);
/// The camera's range of the setting and its value now; nullopt when it lacks the feature.
struct FloatState {
  double min = 0;
  double max = 0;
  double value = 0;
};
std::optional<FloatState> read_float(ArvCamera* camera, const CameraFloat& setting);
/// Sets a boolean and checks the read-back.
void set_bool(ArvCamera* camera, const std::string& feature, bool value);
void execute(ArvCamera* camera, const std::string& feature);
std::int64_t get_int(ArvCamera* camera, const std::string& feature);
bool get_bool(ArvCamera* camera, const std::string& feature);
/// String or enumeration entry name.
std::string get_string(ArvCamera* camera, const std::string& feature);
/// The entries an enumeration offers now (its selector's current value applies).
std::vector<std::string> enum_entries(ArvCamera* camera, const std::string& feature);

}  // namespace omniprof::genicam
