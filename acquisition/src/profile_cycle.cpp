// SPDX-License-Identifier: BSD-3-Clause
#include "profile_cycle.hpp"

#include <array>
#include <span>

#include "omniprof/core/exposure_merge.hpp"

namespace omniprof::detail {

ProfileCycle::ProfileCycle(std::size_t length) : held_(length) {}

const Profile* ProfileCycle::merge(std::size_t count) {
  std::array<const Profile*, kMaxExposureCycle> cycle{};
  for (std::size_t k = 0; k < count; ++k) cycle[k] = &held_[k];
  merge_exposures(std::span<const Profile* const>(cycle.data(), count), merged_);
  return &merged_;
}

const Profile* ProfileCycle::add(const Profile& profile) {
  // Exposures rise through a cycle: one that does not rise starts the next cycle.
  const Profile* done = nullptr;
  if (count_ > 0 && profile.frame.exposure_us <= held_[count_ - 1].frame.exposure_us) {
    done = merge(count_);
    count_ = 0;
  }
  held_[count_++] = profile;
  if (count_ == held_.size()) {
    done = merge(count_);
    count_ = 0;
  }
  return done;
}

}  // namespace omniprof::detail
