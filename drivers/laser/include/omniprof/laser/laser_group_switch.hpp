// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Instrument's LaserSwitch over a LaserGroup: the lasers named by URI act as one, on
// only while the camera acquires (LaserSession), off on every way out.
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "omniprof/acquisition/laser_switch.hpp"
#include "omniprof/core/frame_source.hpp"
#include "omniprof/laser/laser_group.hpp"
#include "omniprof/laser/laser_session.hpp"

namespace omniprof {

class LaserGroupSwitch final : public LaserSwitch {
 public:
  /// Opens every URI (open_laser, with `camera` as the context of a camera-line laser,
  /// which must outlive this) and reads the identities; all lasers are off afterwards.
  /// ConfigError for a bad URI, DeviceError from a device.
  LaserGroupSwitch(const std::vector<std::string>& uris, FrameSource* camera);
  ~LaserGroupSwitch() override;  ///< off, if still on

  const std::vector<LaserDevice>& devices() const override { return devices_; }
  void start() override;
  bool stop() noexcept override;
  bool emergency_off() noexcept override;
  LaserSwitchStatus status() noexcept override;
  std::string error() const override;

 private:
  std::vector<LaserDevice> devices_;
  LaserGroup group_;
  std::optional<LaserSession> session_;
  mutable std::mutex mutex_;  // error_
  std::string error_;
};

}  // namespace omniprof
