// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/target_observations.hpp"

#include "omniprof/core/errors.hpp"

namespace omniprof {

SegmentObservation observation_of(const SegmentEnds& ends, std::uint64_t frame, double length) {
  SegmentObservation o;
  o.frame = frame;
  for (int e = 0; e < 2; ++e) {
    o.ends[e] = ends.ends[e];
    o.sigma[e] = ends.sigma[e];
  }
  o.length = length;
  return o;
}

TargetObservations observe_target(const DatasetReader& reader, TargetEdgeFinder& finder, double length) {
  TargetObservations out;
  DecodeBuffer buffer;
  for (std::size_t k = 0; k < reader.size(); ++k) {
    const std::uint64_t index = reader.info(k).index;
    ++out.frames;
    FrameView view;
    try {
      view = reader.read(k, buffer);
    } catch (const FormatError& e) {
      out.rejected.push_back({index, e.what()});
      continue;
    }
    const TargetFrameResult found = finder.find(view);
    if (found.segments.empty()) {
      out.rejected.push_back({index, found.reason});
      continue;
    }
    for (const SegmentEnds& s : found.segments) out.segments.push_back(observation_of(s, index, length));
  }
  return out;
}

}  // namespace omniprof
