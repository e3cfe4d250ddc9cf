// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The typed exception hierarchy of the control path. Data-path problems are
// reported per frame (status, counters) instead.
#include <stdexcept>
#include <string>

namespace omniprof {

/// Base of every exception OmniProf throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An invalid configuration value: a sensor file key, a CLI option, a design
/// specification. `key()` names what to fix (for example "mirror.focal_length").
class ConfigError : public Error {
 public:
  ConfigError(std::string key, const std::string& message)
      : Error(key.empty() ? message : key + ": " + message), key_(std::move(key)) {}
  const std::string& key() const noexcept { return key_; }

 private:
  std::string key_;
};

/// A file or stream that cannot be opened, read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

/// Data that is present but malformed: a corrupt image, a bad CSV row, a
/// truncated container. The message names the file (and line where there is one).
class FormatError : public Error {
 public:
  using Error::Error;
};

/// A value outside the domain of the sensor model (for example 2ar >= 1).
class DomainError : public Error {
 public:
  using Error::Error;
};

/// A device (camera, laser, odometry link) that fails or refuses a request.
class DeviceError : public Error {
 public:
  using Error::Error;
};

/// The device stopped answering (cable pulled, power lost).
class DeviceLostError : public DeviceError {
 public:
  using DeviceError::DeviceError;
};

/// A run stopped on request (a signal, its caller) before it finished; what it was
/// writing is left out, never half written.
class Interrupted : public Error {
 public:
  using Error::Error;
};

/// A calibration that cannot produce a trustworthy result from its input.
class CalibrationError : public Error {
 public:
  using Error::Error;
};

}  // namespace omniprof
