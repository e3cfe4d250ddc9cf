// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Multiple-exposure (HDR) profiles: the profiles of one cycle of exposures merged per ray
// (docs/capture.md, "Multiple exposures").
#include <span>

#include "omniprof/core/profile.hpp"

namespace omniprof {

/// Most exposures a cycle holds.
inline constexpr std::size_t kMaxExposureCycle = 5;

/// Merges one cycle (1 to kMaxExposureCycle profiles of the same sensor, any order) into
/// `out`: on each ray the peak of the lowest exposure (FrameInfo::exposure_us) whose peak is
/// not saturated wins; a ray saturated at every exposure keeps its lowest exposure's peak.
/// `out.frame` is the first profile's frame. ConfigError for an empty or oversized cycle.
void merge_exposures(std::span<const Profile* const> cycle, Profile& out);

}  // namespace omniprof
