// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/laser_group_switch.hpp"

#include <fmt/format.h>

#include "omniprof/laser/open_laser.hpp"

namespace omniprof {

LaserGroupSwitch::LaserGroupSwitch(const std::vector<std::string>& uris, FrameSource* camera) {
  for (const std::string& uri : uris) {
    std::unique_ptr<LaserController> laser = open_laser(uri, LaserContext{camera});
    laser->set_emission(false);
    const LaserIdentity id = laser->identity();
    devices_.push_back({uri, laser->describe(), id.model, id.serial, id.firmware});
    group_.add(std::move(laser));
  }
}

LaserGroupSwitch::~LaserGroupSwitch() = default;  // the session's destructor switches off

void LaserGroupSwitch::start() {
  if (group_.size() == 0) return;
  session_.emplace(group_);
}

bool LaserGroupSwitch::stop() noexcept {
  if (!session_) return true;
  try {
    session_->stop();
    return true;
  } catch (const std::exception& e) {
    const std::lock_guard lock(mutex_);
    error_ = fmt::format("the lasers did not confirm off: {}", e.what());
    return false;
  }
}

bool LaserGroupSwitch::emergency_off() noexcept { return group_.size() == 0 || group_.switch_off(); }

LaserSwitchStatus LaserGroupSwitch::status() noexcept {
  LaserSwitchStatus out;
  out.lasers = group_.size();
  if (group_.size() == 0) return out;
  try {
    for (const LaserStatus& s : group_.member_status()) {
      out.emitting += s.emission;
      out.faults += s.fault;
      out.interlocks_open += s.interlock_open;
    }
  } catch (const std::exception& e) {
    out = {group_.size(), 0, 0, 0, e.what()};
  }
  return out;
}

std::string LaserGroupSwitch::error() const {
  const std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace omniprof
