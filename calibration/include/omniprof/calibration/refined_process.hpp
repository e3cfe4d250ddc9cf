// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `omniprof process --refine`: the processing pipeline with the odometry corrected by
// TrajectoryRefiner between extraction and writing (docs/reconstruction.md).
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "omniprof/calibration/trajectory_refiner.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/io/process.hpp"

namespace omniprof {

struct RefinedProcessOptions {
  RefinerOptions refiner;
  int point_stride = 8;  ///< every n-th point of a profile is registered (all are written)
  /// Refined T_world_base at the frame times (odometry.csv layout); empty: none written.
  std::filesystem::path trajectory;
  /// Called with the number of frames when refinement begins (after the last frame is
  /// extracted), e.g. to say so: it is a silent stage of some seconds.
  std::function<void(std::size_t frames)> refining;
};

struct RefinedProcessResult {
  ProcessSummary summary;
  RefinerReport report;
  std::vector<PoseSample> trajectory;  ///< refined base poses of the processed frames
};

/// process_dataset() with refinement; writes `refined.trajectory` atomically after the clouds.
/// options.stop also ends the refinement (Interrupted; nothing is left under the outputs).
RefinedProcessResult process_refined(ProcessOptions options, const RefinedProcessOptions& refined);

/// The same for `options.frames` of an open dataset (all of it when unset), its points
/// handed to `writers` (none: the trajectory only), which the caller commits: the frames
/// are refined together, so a range split across calls would be refined piecewise.
/// `refined.trajectory` must be empty (the result holds it).
RefinedProcessResult process_frames_refined(const DatasetReader& reader, ProcessOptions options,
                                            const RefinedProcessOptions& refined,
                                            std::span<CloudWriter* const> writers);

/// The `refinement` object of `omniprof process --refine --json` without "trajectory", as
/// JSON text (docs/reconstruction.md).
std::string refiner_report_json(const RefinerReport& report);

/// The profiles the refiner registers: every `point_stride`-th point of each frame.
std::vector<ScanProfile> scan_profiles(const std::vector<SensorFrameCloud>& frames, int point_stride);

}  // namespace omniprof
