// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The profiles of a multiple-exposure cycle, collected in frame order and merged once the
// cycle is complete (merge_exposures). A cycle that restarts early (a frame lost) is merged
// with what it holds.
#include <cstddef>
#include <vector>

#include "omniprof/core/profile.hpp"

namespace omniprof::detail {

class ProfileCycle {
 public:
  /// `length`: exposures in the cycle (2 to 5).
  explicit ProfileCycle(std::size_t length);

  /// Adds the next profile; returns the merged profile of a cycle it completes (or of the
  /// cycle it shows to have ended early), valid until the next call; nullptr otherwise.
  const Profile* add(const Profile& profile);

 private:
  const Profile* merge(std::size_t count);

  std::vector<Profile> held_;  // capacity kept: no allocation per frame once warm
  std::size_t count_ = 0;
  Profile merged_;
};

}  // namespace omniprof::detail
