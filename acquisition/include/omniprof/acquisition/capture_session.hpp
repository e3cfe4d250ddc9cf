// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Live acquisition: frames from any FrameSource recorded into a dataset, extracted and
// reconstructed as they arrive, until a frame count, a duration or a stop request.
#include <Eigen/Geometry>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omniprof/core/exposure_controller.hpp"
#include "omniprof/core/frame_source.hpp"
#include "omniprof/core/image_format.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/core/profile.hpp"

namespace omniprof {

struct CaptureStats {
  std::uint64_t frames = 0;      ///< recorded in the dataset
  std::uint64_t incomplete = 0;  ///< of those, with missing data
  std::uint64_t profiles = 0;    ///< frames extracted
  std::uint64_t points = 0;      ///< points reconstructed
  std::uint64_t unposed = 0;     ///< extracted frames left out of the cloud: no odometry at their time
  std::size_t queue_high_water =
      0;                      ///< most frames ever waiting for extraction while holding a source buffer
  std::uint64_t spilled = 0;  ///< frames extraction read back from frames.raw, having fallen behind
  std::size_t behind_high_water = 0;  ///< most recorded frames ever waiting for extraction, both kinds
  std::uint64_t bytes = 0;            ///< pixel bytes recorded
  double elapsed_s = 0;               ///< from the first frame
  SourceCounters source;              ///< the source's own counters
  std::vector<SourceGap> gaps;        ///< indices are of frames recorded
  ExposureSetting exposure;           ///< what the last recorded frame was taken with (0: unknown)
  bool exposure_searching = false;    ///< auto: the line is lost and the range is being searched
  std::uint64_t merged = 0;           ///< multiple: merged profiles (one a cycle)
  bool stopped = false;               ///< ended by a stop request
  std::string error;                  ///< why recording stopped early (disk full...), empty otherwise
};

struct CaptureOptions {
  std::filesystem::path output;           ///< dataset folder
  ImageFormat format = ImageFormat::Raw;  ///< raw container keeps up with the camera
  bool overwrite = false;
  std::uint64_t max_frames = 0;                ///< 0: no limit
  double max_duration_s = 0;                   ///< 0: no limit
  bool extract = true;                         ///< live peak extraction
  std::optional<std::filesystem::path> cloud;  ///< point cloud to write (needs extraction)
  /// ROS 2 recording (.mcap): a PointCloud2 a profile and the transforms, as `cloud` writes
  /// an .mcap (docs/formats.md); besides `cloud`, with extraction.
  std::optional<std::filesystem::path> mcap;
  /// T_world_base samples for the cloud and odometry.csv; empty: identity (sensor frame + mount).
  std::vector<PoseSample> odometry;
  /// Live odometry: T_world_base of a frame, or nullopt to flag it and keep it out of the
  /// cloud (counted in `unposed`). Called on the processing thread in frame order (so only
  /// with extraction); it may block briefly for odometry still in flight. Replaces `odometry`.
  std::function<std::optional<Eigen::Isometry3d>(const FrameInfo&)> pose_for_frame;
  /// Called just before the source starts (an exception from it ends the capture before
  /// the source starts) and just after it stops: lasers on only while acquiring.
  std::function<void()> acquisition_started;
  std::function<void()> acquisition_stopped;
  /// A source lost (FetchStatus::Lost) for longer than this ends the capture with `error`
  /// set; 0: keep trying to reconnect until another limit ends the capture.
  double max_lost_s = 0;
  const std::atomic<bool>* stop = nullptr;  ///< set (by a signal handler) to end cleanly
  /// Recorded frames that may wait for extraction holding a source buffer (keep it below the
  /// source's buffer count).
  std::size_t queue_depth = 3;
  /// With the raw format, recorded frames beyond `queue_depth` that may wait for extraction
  /// without a buffer: the source gets it back at once and extraction reads the pixels back
  /// from frames.raw. Only when both limits are reached does taking frames wait. 0: never.
  std::size_t spill_depth = 4096;
  /// Added to the processing thread's niceness (0-19), so that taking and recording frames,
  /// and the camera driver's receiving thread, win the CPU; processing catches up after.
  int processing_nice = 10;
  /// Called on the processing thread after each extraction with T_world_base at the frame's
  /// time (nullopt: none) - the live view. Keep it quick: it delays processing, never recording.
  std::function<void(const FrameView&, const Profile&, const std::optional<Eigen::Isometry3d>&)>
      profile_ready;
  /// Exposure control (docs/capture.md, "Exposure control"); auto and multiple need
  /// extraction and a source with an ExposureActuator (ConfigError otherwise).
  ExposureControlConfig exposure;
  /// Auto: taking the next frame waits while more than this many recorded frames wait for
  /// their measure, so the loop never steers on stale frames (0: never wait).
  std::size_t exposure_lag = 2;
  double progress_interval_s = 1.0;
  std::function<void(const CaptureStats&)> progress;  ///< called every progress_interval_s
};

/// Runs a capture: this thread takes frames from the source and records them, a second one
/// (at a lower priority) extracts and reconstructs them in order. When recording ends the
/// source is stopped at once, and what still waits is processed before returning.
/// Control-path problems before recording starts (bad output folder, sensor mismatch)
/// throw; a write failure during recording (disk full) ends the capture with `error` set
/// and every frame written before it intact and readable.
CaptureStats run_capture(FrameSource& source, const CaptureOptions& options);

}  // namespace omniprof
