#include "omniprof/calibration/target_observations.hpp"

#include "omniprof/errors.hpp"

namespace omniprof {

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
    for (const SegmentEnds& s : found.segments) {
      SegmentObservation o;
      o.frame = index;
      for (int e = 0; e < 2; ++e) {
        o.ends[e] = s.ends[e];
        o.sigma[e] = s.sigma[e];
      }
      o.length = length;
      out.segments.push_back(o);
    }
  }
  return out;
}

}  // namespace omniprof
