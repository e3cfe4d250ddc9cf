// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// PeakSelection::Continuity (docs/extraction.md, "Selection"): on each ray, the candidate
// that continues the neighbouring rays' line furthest; internal to the extractor.
#include <cstdint>
#include <vector>

namespace omniprof::extraction {

/// Candidates of the in-fan rays, `per_ray` slots a ray (slot s holds count[s] of them).
struct CandidateTable {
  int per_ray = 4;
  std::vector<std::int32_t> ray;    // ray index of each slot
  std::vector<std::int32_t> count;  // candidates on each slot
  std::vector<float> position;      // samples along the ray, [slot * per_ray + i]
  std::vector<float> height;        // above the local background
  std::vector<std::int32_t> left;   // scratch: chain lengths
  std::vector<std::int32_t> right;
  std::vector<std::int32_t> under;  // scratch: per slot, the line under a chosen reflection

  /// Sizes for `slots` rays (allocates only when it grows).
  void reserve(std::size_t slots);
};

/// For every slot, the candidate on the longest chain of candidates whose positions
/// change by at most `step` samples to the next ray (across up to 23 rays without a
/// candidate, 1 sample more a ray); ties go to the higher.
/// A choice that the chosen lines on both sides (where they agree) do not continue is
/// replaced by the ray's candidate on their line, or by none. Where the frame shows a
/// reflection at a fixed radial offset and a run of rays chose it over a brighter line,
/// those rays take the line. Writes -1 for slots without a choice.
void choose_by_continuity(CandidateTable& table, std::size_t slots, float step,
                          std::vector<std::int32_t>& choice);

}  // namespace omniprof::extraction
