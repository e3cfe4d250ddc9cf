#pragma once
// The live odometry of `omniprof capture`: each frame is paired with the pose at its
// arrival time through the PoseBuffer's T_s rule (waiting, bounded, for a sample still in
// flight); unmatched frames are flagged and kept out of the cloud. The dataset gets the
// poses used (odometry.csv, docs/formats.md) and every frame's match (frame_poses.csv).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "omniprof/core/frame.hpp"
#include "omniprof/odometry/odometry_source.hpp"

namespace omniprof {
class SerialEncoderSource;
}

namespace omniprof::cli {

class CaptureOdometry {
 public:
  /// Opens the link (open_odometry). `latency` is how long past a frame's time plus T_s a
  /// frame may wait for the sample after it.
  CaptureOdometry(const std::string& uri, std::chrono::milliseconds latency);
  ~CaptureOdometry();
  CaptureOdometry(const CaptureOdometry&) = delete;
  CaptureOdometry& operator=(const CaptureOdometry&) = delete;

  /// Blocks until samples arrive and the clock offset is known, at most `timeout`; false
  /// when the link is not ready by then (frames are flagged until it is).
  bool wait_ready(std::chrono::milliseconds timeout);
  /// T_world_base of a frame, or nullopt (flagged). Frames come in order from one thread.
  std::optional<Eigen::Isometry3d> pose_for(const FrameInfo& info);

  /// "odom 50.0 Hz  age 12 ms  matched 40  unmatched 2  gaps 0" for the progress line.
  std::string progress_text();
  nlohmann::json json() const;
  /// odometry.csv (matched frames' poses at their timestamp_ns) and frame_poses.csv.
  void write(const std::filesystem::path& dataset) const;
  OdometrySource& source() { return *source_; }

 private:
  struct Record {
    FrameInfo frame;
    PoseMatch match;
    std::optional<double> ticks;  // encoder count at the frame (serial encoder)
  };

  std::unique_ptr<OdometrySource> source_;
  SerialEncoderSource* encoder_ = nullptr;
  std::chrono::milliseconds latency_;
  std::vector<Record> records_;  // the processing thread's until write()
  std::uint64_t rate_samples_ = 0;
  std::int64_t rate_ns_ = 0;
  double rate_hz_ = 0;
};

}  // namespace omniprof::cli
