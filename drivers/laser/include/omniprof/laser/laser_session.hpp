// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Lasers on for exactly as long as an acquisition runs: switched on by the
// constructor, off by stop() or, on every other way out (error, exception,
// early return), by the destructor.
#include "omniprof/laser/laser_controller.hpp"

namespace omniprof {

class LaserSession {
 public:
  /// Switches on; if that fails the laser is switched off again and the error rethrown.
  explicit LaserSession(LaserController& laser);
  ~LaserSession();  ///< switch_off() unless stop() already succeeded
  LaserSession(const LaserSession&) = delete;
  LaserSession& operator=(const LaserSession&) = delete;

  /// Normal end of acquisition; throws DeviceError when the laser does not confirm off.
  void stop();
  bool active() const { return active_; }

 private:
  LaserController& laser_;
  bool active_ = false;
};

}  // namespace omniprof
