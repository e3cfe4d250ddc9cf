// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Several lasers driven as one (the paper's three 90-degree fans make one
// 270-degree plane): all on or none.
#include <memory>
#include <vector>

#include "omniprof/laser/laser_controller.hpp"

namespace omniprof {

class LaserGroup final : public LaserController {
 public:
  LaserGroup() = default;
  explicit LaserGroup(std::vector<std::unique_ptr<LaserController>> members);

  void add(std::unique_ptr<LaserController> member);
  std::size_t size() const { return members_.size(); }
  LaserController& member(std::size_t i) { return *members_.at(i); }
  /// One status per member, in order.
  std::vector<LaserStatus> member_status();

  /// Members' descriptions joined with " + ".
  std::string describe() const override;
  /// Models and serials joined with " + ".
  LaserIdentity identity() override;
  /// On: each member in turn; if one fails, every member is switched off and the
  /// error (naming the member) is rethrown. Off: every member is tried, the first
  /// failure rethrown afterwards.
  void set_emission(bool on) override;
  /// The same power for every member.
  void set_power_mw(double milliwatts) override;
  /// emission if any member emits, fault/interlock if any member reports one,
  /// power the sum when every member reports it, temperature the highest.
  LaserStatus status() override;
  /// Every member, even after one fails; true when all confirmed.
  bool switch_off() noexcept override;

 private:
  std::vector<std::unique_ptr<LaserController>> members_;
};

}  // namespace omniprof
