// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The instrument: a frame source (camera, sim:, replay:) with its lasers and live odometry,
// capturing to a complete dataset (frames, frames.csv, sensor.json, lasers.json,
// frame_poses.csv, odometry.csv; docs/formats.md) with live extraction and the cloud, and
// reporting health. `omniprof capture` and Python's omniprof.Instrument are thin layers
// over it (docs/capture.md).
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "omniprof/acquisition/capture_session.hpp"
#include "omniprof/acquisition/instrument_health.hpp"
#include "omniprof/acquisition/laser_switch.hpp"
#include "omniprof/acquisition/pose_feed.hpp"
#include "omniprof/core/frame_source.hpp"

namespace omniprof {

struct InstrumentOptions {
  /// Where and how to record. The instrument's parts supply `odometry` (the source's own
  /// samples), `pose_for_frame` (the PoseFeed), `acquisition_started`/`acquisition_stopped`
  /// (the lasers), `stop` (request_stop()) and `progress`: setting one is a ConfigError.
  CaptureOptions capture;
  /// How long to wait for synchronised odometry before the first frame.
  std::chrono::milliseconds odometry_wait{3000};
  /// Called every capture.progress_interval_s on the capturing thread.
  std::function<void(const InstrumentHealth&)> progress;
  /// Called on the capturing thread with something worth telling (odometry not ready yet).
  std::function<void(const std::string&)> warning;
};

class Instrument {
 public:
  /// `lasers` and `odometry` may be null. The lasers may use the source (a camera's
  /// output line): they are destroyed first.
  explicit Instrument(std::unique_ptr<FrameSource> source, std::unique_ptr<LaserSwitch> lasers = nullptr,
                      std::unique_ptr<PoseFeed> odometry = nullptr);
  ~Instrument();
  Instrument(const Instrument&) = delete;
  Instrument& operator=(const Instrument&) = delete;

  /// Records one dataset until a limit, the end of the source, request_stop() or an error
  /// (the report's capture.error). lasers.json, frame_poses.csv and odometry.csv are
  /// written whatever ended it, once the dataset exists. Control-path problems before
  /// recording (bad output folder, sensor mismatch, a laser refusing) throw, lasers off.
  InstrumentHealth capture(const InstrumentOptions& options);
  /// From any thread (a signal watcher): lasers off at once (logged with `why`), then the
  /// capture winds down as for a stop. A request before capture() ends that capture at once
  /// (and is in its lasers.json).
  void request_stop(const std::string& why) noexcept;

  FrameSource& source() { return *source_; }
  LaserSwitch* lasers() { return lasers_.get(); }
  PoseFeed* odometry() { return odometry_.get(); }

 private:
  CaptureOptions compose(const InstrumentOptions& options);
  void lasers_on();
  void lasers_off();
  bool take_lasers_on();
  void log(bool on, bool confirmed, const std::string& cause);
  InstrumentHealth health(const CaptureStats& stats, const std::filesystem::path& output, bool poll_lasers);
  void write_device_files(const std::filesystem::path& dataset, CaptureStats& stats);
  void finish();  // ready for the next capture: logs cleared, a stop request consumed

  std::unique_ptr<FrameSource> source_;
  std::unique_ptr<LaserSwitch> lasers_;
  std::unique_ptr<PoseFeed> odometry_;
  std::atomic<bool> stop_{false};
  bool recording_ = false;    // the dataset exists: acquisition_started ran
  mutable std::mutex mutex_;  // the laser log, shared with request_stop()
  std::vector<LaserEvent> events_;
  bool lasers_on_ = false;
  bool off_confirmed_ = true;
  std::string laser_error_;
  std::vector<FramePoseRecord> poses_;  // the processing thread's during a capture
};

}  // namespace omniprof
