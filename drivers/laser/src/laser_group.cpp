// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/laser_group.hpp"

#include <algorithm>
#include <exception>

#include "omniprof/core/errors.hpp"

namespace omniprof {

LaserGroup::LaserGroup(std::vector<std::unique_ptr<LaserController>> members) {
  for (auto& m : members) add(std::move(m));
}

void LaserGroup::add(std::unique_ptr<LaserController> member) {
  if (!member) throw ConfigError("laser", "empty laser in a group");
  members_.push_back(std::move(member));
}

std::vector<LaserStatus> LaserGroup::member_status() {
  std::vector<LaserStatus> out;
  out.reserve(members_.size());
  for (auto& m : members_) out.push_back(m->status());
  return out;
}

std::string LaserGroup::describe() const {
  std::string text;
  for (const auto& m : members_) text += (text.empty() ? "" : " + ") + m->describe();
  return text.empty() ? "no lasers" : text;
}

LaserIdentity LaserGroup::identity() {
  LaserIdentity id;
  for (auto& m : members_) {
    const LaserIdentity one = m->identity();
    id.model += (id.model.empty() ? "" : " + ") + one.model;
    id.serial += (id.serial.empty() ? "" : " + ") + one.serial;
    id.firmware += (id.firmware.empty() ? "" : " + ") + one.firmware;
  }
  return id;
}

void LaserGroup::set_emission(bool on) {
  if (on) {
    for (auto& m : members_) {
      try {
        m->set_emission(true);
      } catch (const Error& e) {
        switch_off();
        throw DeviceError(m->describe() + " failed to switch on, all lasers switched off: " + e.what());
      }
    }
    return;
  }
  std::exception_ptr first;
  for (auto& m : members_) {
    try {
      m->set_emission(false);
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

void LaserGroup::set_power_mw(double milliwatts) {
  for (auto& m : members_) m->set_power_mw(milliwatts);
}

LaserStatus LaserGroup::status() {
  LaserStatus total;
  double power = 0;
  bool all_power = !members_.empty();
  for (auto& m : members_) {
    const LaserStatus s = m->status();
    total.emission = total.emission || s.emission;
    total.fault = total.fault || s.fault;
    total.interlock_open = total.interlock_open || s.interlock_open;
    total.fault_code |= s.fault_code;
    if (s.power_mw) power += *s.power_mw;
    all_power = all_power && s.power_mw.has_value();
    if (s.temperature_c)
      total.temperature_c = std::max(total.temperature_c.value_or(*s.temperature_c), *s.temperature_c);
  }
  if (all_power) total.power_mw = power;
  return total;
}

bool LaserGroup::switch_off() noexcept {
  bool all = true;
  for (auto& m : members_) all = m->switch_off() && all;
  return all;
}

}  // namespace omniprof
