// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The processing pipeline behind `omniprof process`: frames of a dataset to a
// world-frame point cloud. Workers read, decode, extract and reconstruct frames in
// parallel; the calling thread writes their points in frame order.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "omniprof/core/extractor.hpp"
#include "omniprof/core/frame_range.hpp"
#include "omniprof/core/reconstruction.hpp"
#include "omniprof/io/cloud_writer.hpp"

namespace omniprof {

class DatasetReader;

/// The most worker threads a run takes: more only cost memory (each holds a frame).
constexpr int kMaxProcessThreads = 256;

struct ProcessProgress {
  std::uint64_t frames_done = 0;  ///< written or skipped
  std::uint64_t frames_total = 0;
  std::uint64_t points = 0;
  std::uint64_t skipped_frames = 0;
  double seconds = 0;
};

/// One profile's points in the sensor frame with its odometry pose, as handed to
/// ProcessOptions::refine.
struct SensorFrameCloud {
  CloudFrame frame;                ///< index, time and odometry pose T_world_base
  std::vector<CloudPoint> points;  ///< sensor frame
};

struct ProcessOptions {
  std::filesystem::path dataset;
  /// One or more clouds (.obj, .ply, .pcd, .las, .mcap), written together from the same points.
  std::vector<std::filesystem::path> outputs;
  /// Format options; `rays` and `base_sensor` are taken from the sensor file.
  CloudWriterOptions cloud;
  std::optional<std::filesystem::path> sensor;  ///< instead of DATASET/sensor.json
  ExtractorOptions extraction;
  ReconstructionOptions reconstruction;
  int threads = 0;  ///< worker threads, 0..kMaxProcessThreads; 0 = one per core
  /// When set and it becomes true, the run ends with Interrupted (checked every frame);
  /// process_dataset then leaves nothing under the outputs.
  const std::atomic<bool>* stop = nullptr;
  /// Only these frames; their points are exactly those the whole run writes for them,
  /// in the same order. Unset: every frame.
  std::optional<FrameRange> frames;
  /// Called on the calling thread after each frame; keep it cheap.
  std::function<void(const ProcessProgress&)> progress;
  /// When set, the processed frames are held in the sensor frame until the last one,
  /// handed to `refine` with the sensor file in use (it may change their world_base),
  /// then posed and written.
  std::function<void(std::vector<SensorFrameCloud>&, const SensorConfig&)> refine;
};

struct ProcessSummary {
  std::uint64_t frames = 0;  ///< frames in the dataset (in the range when one is given)
  std::uint64_t processed_frames = 0;
  std::uint64_t skipped_frames = 0;  ///< outside the odometry time span
  std::uint64_t incomplete_frames = 0;
  std::uint64_t points = 0;
  std::uint64_t filtered_points = 0;  ///< dropped by max_range_sigma
  std::uint64_t invalid_points = 0;   ///< peaks outside the model's domain
  std::uint64_t rays_in_fan = 0;      ///< summed over processed frames
  std::uint64_t rays_with_peak = 0;
  double min_frame_coverage = 0;   ///< lowest rays_with_peak / rays_in_fan of a processed frame
  std::uint64_t ignored_tail = 0;  ///< see DatasetReader::ignored_tail()
  int threads = 0;
  double seconds = 0;
  double fps = 0;  ///< frames (processed or skipped) per second
};

/// Runs the whole pipeline and commits the output files. On any error (IoError,
/// FormatError, ConfigError, with the file named; Interrupted) nothing is left under any
/// of `options.outputs` and the exception propagates. Temporaries of the outputs that a
/// killed run left (their process gone) are removed first.
ProcessSummary process_dataset(const ProcessOptions& options);

/// The same pipeline on a dataset already open, into writers the caller owns and
/// commits (options.dataset, sensor and outputs are not used). Throws ConfigError
/// (key "frames") for a range outside the dataset.
ProcessSummary process_frames(const DatasetReader& reader, const ProcessOptions& options,
                              std::span<CloudWriter* const> writers);

}  // namespace omniprof
