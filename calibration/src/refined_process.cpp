// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/refined_process.hpp"

#include <nlohmann/json.hpp>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/odometry.hpp"

namespace omniprof {

std::vector<ScanProfile> scan_profiles(const std::vector<SensorFrameCloud>& frames, int point_stride) {
  if (point_stride < 1) throw ConfigError("point_stride", "must be >= 1");
  std::vector<ScanProfile> profiles;
  profiles.reserve(frames.size());
  for (const auto& f : frames) {
    ScanProfile p;
    p.timestamp_ns = f.frame.timestamp_ns;
    p.world_base = f.frame.world_base;
    for (std::size_t i = 0; i < f.points.size(); i += static_cast<std::size_t>(point_stride)) {
      p.points.emplace_back(f.points[i].x, f.points[i].y, f.points[i].z);
    }
    profiles.push_back(std::move(p));
  }
  return profiles;
}

std::string refiner_report_json(const RefinerReport& r) {
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : r.windows) {
    windows.push_back({{"first_frame", w.first},
                       {"frames", w.count},
                       {"iterations", w.iterations},
                       {"residuals", w.residuals},
                       {"rms_before", w.rms_before},
                       {"rms_after", w.rms_after},
                       {"degenerate", w.degenerate}});
  }
  nlohmann::json doc{{"windows", windows},
                     {"window_count", r.windows.size()},
                     {"degenerate_windows", r.degenerate_windows},
                     {"iterations", r.iterations},
                     {"rms_before", r.rms_before},
                     {"rms_after", r.rms_after},
                     {"seconds", r.seconds}};
  if (const auto& b = r.heading_bias) {
    doc["heading_bias"] = {
        {"applied", b->applied},    {"deg_per_m", b->deg_per_m}, {"sigma_deg_per_m", b->sigma_deg_per_m},
        {"walls", b->walls},        {"points", b->points},       {"rms_before", b->rms_before},
        {"rms_after", b->rms_after}};
  }
  return doc.dump();
}

namespace {

// Makes the pipeline hand its frames to the refiner before writing; the refined poses
// replace the odometry's and go into `result.trajectory`.
void refine_before_writing(ProcessOptions& options, const RefinedProcessOptions& refined,
                           RefinedProcessResult& result) {
  if (refined.point_stride < 1) throw ConfigError("point_stride", "must be >= 1");
  const TrajectoryRefiner check(Eigen::Isometry3d::Identity(),
                                refined.refiner);  // bad options fail before any work
  RefinerOptions refiner_options = refined.refiner;
  if (refiner_options.stop == nullptr) refiner_options.stop = options.stop;
  options.refine = [&refined, &result, refiner_options](std::vector<SensorFrameCloud>& frames,
                                                        const SensorConfig& sensor) {
    if (refined.refining) refined.refining(frames.size());
    const TrajectoryRefiner refiner(sensor.mount, refiner_options);
    const auto poses = refiner.refine(scan_profiles(frames, refined.point_stride), &result.report);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      frames[i].frame.world_base = poses[i];
      PoseSample sample;
      sample.timestamp_ns = frames[i].frame.timestamp_ns;
      sample.position = poses[i].translation();
      sample.rotation = Eigen::Quaterniond(poses[i].linear()).normalized();
      result.trajectory.push_back(sample);
    }
  };
}

}  // namespace

RefinedProcessResult process_refined(ProcessOptions options, const RefinedProcessOptions& refined) {
  RefinedProcessResult result;
  refine_before_writing(options, refined, result);
  result.summary = process_dataset(options);
  if (!refined.trajectory.empty()) write_odometry_csv(refined.trajectory, result.trajectory);
  return result;
}

RefinedProcessResult process_frames_refined(const DatasetReader& reader, ProcessOptions options,
                                            const RefinedProcessOptions& refined,
                                            std::span<CloudWriter* const> writers) {
  if (!refined.trajectory.empty()) {
    throw ConfigError("trajectory", "process_frames_refined returns the trajectory; the caller writes it");
  }
  RefinedProcessResult result;
  refine_before_writing(options, refined, result);
  result.summary = process_frames(reader, options, writers);
  return result;
}

}  // namespace omniprof
