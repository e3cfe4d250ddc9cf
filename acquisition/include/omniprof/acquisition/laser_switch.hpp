// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The lasers as the Instrument needs them: on only while the camera acquires, off on every
// way out, their state for the progress line and the health report. The laser driver
// implements it over a LaserGroup (omniprof/laser/laser_group_switch.hpp); the Instrument
// logs every switch into lasers.json (docs/formats.md).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace omniprof {

/// One laser as lasers.json lists it.
struct LaserDevice {
  std::string uri;  ///< as it was opened
  std::string device;
  std::string model;
  std::string serial;
  std::string firmware;
};

/// One switch, as lasers.json logs it.
struct LaserEvent {
  std::int64_t host_ns = 0;  ///< CLOCK_MONOTONIC, the clock of frames.csv's host_timestamp_ns
  bool on = false;
  bool confirmed = false;
  std::string cause;  ///< "acquisition start", "acquisition end", "SIGINT", "exit"...
};

/// The lasers' state right now.
struct LaserSwitchStatus {
  std::size_t lasers = 0;
  std::size_t emitting = 0;
  std::size_t faults = 0;
  std::size_t interlocks_open = 0;
  std::string error;  ///< the state could not be read: why (the counts are then 0)
};

/// Every call may come from the capture thread; emergency_off() also from another one
/// (a signal watcher) at any time.
class LaserSwitch {
 public:
  virtual ~LaserSwitch() = default;  ///< off, if still on

  virtual const std::vector<LaserDevice>& devices() const = 0;
  /// All on; throws (DeviceError, with every laser off again) when one refuses.
  virtual void start() = 0;
  /// All off at the end of acquisition; false (error() says why) when one did not confirm.
  virtual bool stop() noexcept = 0;
  /// Off at once, whatever the state; true when every laser confirmed.
  virtual bool emergency_off() noexcept = 0;
  virtual LaserSwitchStatus status() noexcept = 0;
  /// Why the last stop() failed, empty otherwise.
  virtual std::string error() const = 0;
};

}  // namespace omniprof
