// SPDX-License-Identifier: BSD-3-Clause
#include "genicam.hpp"

#include <fmt/format.h>

#include <cmath>

#include "omniprof/core/errors.hpp"

namespace omniprof::genicam {

void ErrorSlot::throw_if_failed(const std::string& what) {
  if (error_ == nullptr) return;
  const std::string text = what + ": " + error_->message;
  clear();
  throw DeviceError(text);
}

bool available(ArvCamera* camera, const std::string& feature) {
  ErrorSlot err;
  const bool ok = arv_camera_is_feature_available(camera, feature.c_str(), err.out()) != FALSE;
  return ok && !err.failed();
}

void require(ArvCamera* camera, const std::string& feature) {
  if (!available(camera, feature))
    throw ConfigError(feature, "the camera does not offer this GenICam feature");
}

std::vector<std::string> enum_entries(ArvCamera* camera, const std::string& feature) {
  require(camera, feature);
  ErrorSlot err;
  guint n = 0;
  const char** entries =
      arv_camera_dup_available_enumerations_as_strings(camera, feature.c_str(), &n, err.out());
  err.throw_if_failed(feature);
  std::vector<std::string> names(entries, entries + n);
  g_free(static_cast<void*>(entries));
  return names;
}

std::string set_enum(ArvCamera* camera, const std::string& feature, const std::string& value) {
  const std::vector<std::string> entries = enum_entries(camera, feature);
  bool offered = false;
  std::string list;
  for (const std::string& e : entries) {
    offered = offered || value == e;
    list += (list.empty() ? "" : ", ") + e;
  }
  if (!offered)
    throw ConfigError(feature, fmt::format("the camera does not offer '{}' (it offers: {})", value, list));
  ErrorSlot err;
  arv_camera_set_string(camera, feature.c_str(), value.c_str(), err.out());
  err.throw_if_failed(feature);
  const std::string accepted = get_string(camera, feature);
  if (accepted != value)
    throw ConfigError(feature, fmt::format("set to '{}' but the camera reports '{}'", value, accepted));
  return accepted;
}

std::int64_t set_int(ArvCamera* camera, const std::string& feature, std::int64_t value) {
  require(camera, feature);
  ErrorSlot err;
  gint64 lo = 0;
  gint64 hi = 0;
  arv_camera_get_integer_bounds(camera, feature.c_str(), &lo, &hi, err.out());
  err.throw_if_failed(feature);
  if (value < lo || value > hi) {
    throw ConfigError(feature, fmt::format("{} is outside the camera's range [{}, {}]", value, lo, hi));
  }
  const gint64 inc = arv_camera_get_integer_increment(camera, feature.c_str(), nullptr);
  if (inc > 1 && (value - lo) % inc != 0) {
    throw ConfigError(feature,
                      fmt::format("{} is not {} plus a multiple of the increment {}", value, lo, inc));
  }
  arv_camera_set_integer(camera, feature.c_str(), value, err.out());
  err.throw_if_failed(feature);
  const gint64 back = arv_camera_get_integer(camera, feature.c_str(), err.out());
  err.throw_if_failed(feature);
  if (back != value)
    throw ConfigError(feature, fmt::format("set to {} but the camera reports {}", value, back));
  return back;
}

double set_float(ArvCamera* camera, const CameraFloat& s, double value) {
  // Errors name the feature the camera has, so the user finds it in its documentation.
  const std::string feature =
      available(camera, s.feature) || !available(camera, s.legacy) ? s.feature : s.legacy;
  ErrorSlot err;
  const bool offered = s.available(camera, err.out()) != FALSE;
  err.throw_if_failed(feature);
  if (!offered) throw ConfigError(feature, "the camera does not offer this GenICam feature");
  if (s.auto_available != nullptr && s.auto_available(camera, err.out()) != FALSE) {
    s.set_auto(camera, ARV_AUTO_OFF, err.out());
    err.throw_if_failed(feature + " (automatic mode)");
  }
  double lo = 0;
  double hi = 0;
  s.bounds(camera, &lo, &hi, err.out());
  err.throw_if_failed(feature);
  if (value < lo || value > hi) {
    throw ConfigError(feature, fmt::format("{} is outside the camera's range [{}, {}]", value, lo, hi));
  }
  s.set(camera, value, err.out());
  err.throw_if_failed(feature);
  const double back = s.get(camera, err.out());
  err.throw_if_failed(feature);
  return back;
}

std::optional<FloatState> read_float(ArvCamera* camera, const CameraFloat& s) {
  ErrorSlot err;
  if (s.available(camera, err.out()) == FALSE) return std::nullopt;
  FloatState state;
  s.bounds(camera, &state.min, &state.max, err.out());
  err.throw_if_failed(s.feature);
  state.value = s.get(camera, err.out());
  err.throw_if_failed(s.feature);
  return state;
}

void set_bool(ArvCamera* camera, const std::string& feature, bool value) {
  require(camera, feature);
  ErrorSlot err;
  arv_camera_set_boolean(camera, feature.c_str(), value ? TRUE : FALSE, err.out());
  err.throw_if_failed(feature);
  if (get_bool(camera, feature) != value) {
    throw ConfigError(feature, fmt::format("set to {} but the camera reports {}", value, !value));
  }
}

bool get_bool(ArvCamera* camera, const std::string& feature) {
  ErrorSlot err;
  const gboolean v = arv_camera_get_boolean(camera, feature.c_str(), err.out());
  err.throw_if_failed(feature);
  return v != FALSE;
}

std::string get_string(ArvCamera* camera, const std::string& feature) {
  ErrorSlot err;
  const char* v = arv_camera_get_string(camera, feature.c_str(), err.out());
  err.throw_if_failed(feature);
  return v != nullptr ? v : "";
}

void execute(ArvCamera* camera, const std::string& feature) {
  ErrorSlot err;
  arv_camera_execute_command(camera, feature.c_str(), err.out());
  err.throw_if_failed(feature);
}

std::int64_t get_int(ArvCamera* camera, const std::string& feature) {
  ErrorSlot err;
  const gint64 v = arv_camera_get_integer(camera, feature.c_str(), err.out());
  err.throw_if_failed(feature);
  return v;
}

}  // namespace omniprof::genicam
