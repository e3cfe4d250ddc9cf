// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Segment ends from every frame of a target dataset, ready for estimation or measurement.
#include <vector>

#include "omniprof/calibration/param_estimation.hpp"
#include "omniprof/calibration/target_edges.hpp"
#include "omniprof/io/dataset_reader.hpp"

namespace omniprof {

struct TargetObservations {
  std::vector<SegmentObservation> segments;  ///< every complete segment, labelled with its frame
  std::vector<FrameRejection> rejected;      ///< frames without one (unreadable, no line, cut off), with why
  std::size_t frames = 0;                    ///< frames read
};

/// `ends` found in frame `frame` as an observation of a target `length` metres wide.
SegmentObservation observation_of(const SegmentEnds& ends, std::uint64_t frame, double length);

/// Reads every frame of `reader` and finds its segments with `finder`; each gets
/// `length` (metres) as its true length. A corrupt frame is a rejection, not an
/// error: the others still count.
TargetObservations observe_target(const DatasetReader& reader, TargetEdgeFinder& finder, double length);

}  // namespace omniprof
