// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/calibration_report.hpp"

#include <nlohmann/json.hpp>

namespace omniprof {
namespace {

nlohmann::json ellipse_object(const Ellipse& e) {
  return {{"center", {e.center.x(), e.center.y()}},
          {"axes", {e.major, e.minor}},
          {"angle_deg", e.angle_deg},
          {"eccentricity", e.eccentricity()}};
}

nlohmann::json rejections_object(const std::vector<FrameRejection>& rejected) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : rejected) list.push_back({{"frame", r.frame}, {"reason", r.reason}});
  return list;
}

nlohmann::json old_errors_object(const ParamEstimate& e) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : e.old_errors) list.push_back({{"range", r.range}, {"error", r.error}});
  return list;
}

}  // namespace

CalibrationReport calibrate_parameters(const SensorConfig& start,
                                       std::span<const SegmentObservation> segments, std::size_t frames,
                                       std::vector<FrameRejection> rejected,
                                       const ParamEstimationSettings& settings) {
  CalibrationReport r;
  r.estimate = estimate_parameters(start, segments, settings);
  r.start = start;
  r.frames = frames;
  r.center_estimated = settings.estimate_center;
  r.rejected = std::move(rejected);
  r.rejected.insert(r.rejected.end(), r.estimate.rejected.begin(), r.estimate.rejected.end());
  return r;
}

std::string calibration_report_json(const CalibrationReport& report) {
  const ParamEstimate& e = report.estimate;
  nlohmann::json j = {
      {"focal_length", e.focal_length},
      {"baseline", e.baseline},
      {"curvature", 1.0 / (4.0 * e.focal_length)},
      {"focal_length_sigma", e.focal_length_sigma},
      {"baseline_sigma", e.baseline_sigma},
      {"correlation", e.correlation},
      {"center", {e.center.x(), e.center.y()}},
      {"residual", e.residual},
      {"cost", e.cost},
      {"iterations", e.iterations},
      {"frames", report.frames},
      {"frames_used", e.frames_used},
      {"segments_used", e.segments_used},
      {"rejected", report.rejected.size()},
      {"rejections", rejections_object(report.rejected)},
      {"range_min", e.range_min},
      {"range_max", e.range_max},
      {"start", {{"focal_length", report.start.focal_length}, {"baseline", report.start.baseline}}},
      {"old_errors", old_errors_object(e)},
  };
  if (report.center_estimated) j["center_sigma"] = {e.center_sigma.x(), e.center_sigma.y()};
  return j.dump();
}

std::string ellipse_json(const Ellipse& ellipse) { return ellipse_object(ellipse).dump(); }

}  // namespace omniprof
