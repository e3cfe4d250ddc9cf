#pragma once
// Writing GenICam features through Aravis and reading back what the camera accepted.
// Every failure names the feature: ConfigError when the camera lacks it or refuses the
// value, DeviceError when the transport fails.
#include <arv.h>

#include <cstdint>
#include <initializer_list>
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
/// The first of `names` the camera implements, or "" (SFNC name first, legacy names after).
std::string first_available(ArvCamera* camera, std::initializer_list<const char*> names);
/// Throws ConfigError(feature) when the camera does not offer it.
void require(ArvCamera* camera, const std::string& feature);

/// Sets an enumeration by entry name; throws ConfigError listing the entries on offer.
std::string set_enum(ArvCamera* camera, const std::string& feature, const std::string& value);
std::int64_t set_int(ArvCamera* camera, const std::string& feature, std::int64_t value);
double set_float(ArvCamera* camera, const std::string& feature, double value);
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
