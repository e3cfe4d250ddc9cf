// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/acquisition/instrument.hpp"

#include <fmt/format.h>

#include "instrument_files.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

void require_unset(bool set, const char* key) {
  if (set) throw ConfigError(key, "is the Instrument's own: its parts supply it");
}

}  // namespace

Instrument::Instrument(std::unique_ptr<FrameSource> source, std::unique_ptr<LaserSwitch> lasers,
                       std::unique_ptr<PoseFeed> odometry)
    : source_(std::move(source)), lasers_(std::move(lasers)), odometry_(std::move(odometry)) {
  if (!source_) throw ConfigError("source", "an Instrument needs a frame source");
  poses_.reserve(1 << 14);
}

Instrument::~Instrument() = default;

void Instrument::log(bool on, bool confirmed, const std::string& cause) {
  const std::lock_guard lock(mutex_);
  events_.push_back({monotonic_now_ns(), on, confirmed, cause});
  if (on) {
    lasers_on_ = true;
  } else {
    off_confirmed_ = confirmed;
  }
}

void Instrument::lasers_on() {
  recording_ = true;
  // A stop requested while opening ends the capture at once, the lasers never on.
  if (!lasers_ || stop_.load()) return;
  lasers_->start();
  log(true, true, "acquisition start");
}

bool Instrument::take_lasers_on() {
  const std::lock_guard lock(mutex_);
  const bool on = lasers_on_;
  lasers_on_ = false;
  return on;
}

void Instrument::lasers_off() {
  if (!take_lasers_on()) return;
  const bool confirmed = lasers_->stop();
  if (!confirmed) {
    const std::lock_guard lock(mutex_);
    laser_error_ = lasers_->error().empty() ? "the lasers did not confirm off" : lasers_->error();
  }
  log(false, confirmed, "acquisition end");
}

void Instrument::request_stop(const std::string& why) noexcept {
  try {
    if (lasers_) log(false, lasers_->emergency_off(), why);
  } catch (...) {
    // Logging may fail to allocate; the lasers are off (or tried) and the stop must happen.
  }
  stop_.store(true);
}

CaptureOptions Instrument::compose(const InstrumentOptions& options) {
  CaptureOptions co = options.capture;
  require_unset(!co.odometry.empty(), "odometry");
  require_unset(static_cast<bool>(co.pose_for_frame), "pose_for_frame");
  require_unset(co.acquisition_started || co.acquisition_stopped, "acquisition_started");
  require_unset(co.stop != nullptr, "stop");
  require_unset(static_cast<bool>(co.progress), "progress");
  co.stop = &stop_;
  co.acquisition_started = [this] { lasers_on(); };
  co.acquisition_stopped = [this] { lasers_off(); };
  if (odometry_) {
    if (!co.extract)
      throw ConfigError("odometry",
                        "frames are matched to odometry as they are extracted (extraction is off)");
    co.pose_for_frame = [this](const FrameInfo& info) -> std::optional<Eigen::Isometry3d> {
      poses_.push_back({info, odometry_->pose_for(info)});
      const PoseMatch& m = poses_.back().pose.match;
      if (m.status != MatchStatus::Matched) return std::nullopt;
      return m.pose;
    };
  } else {
    const std::span<const PoseSample> own = source_->odometry();
    co.odometry.assign(own.begin(), own.end());
  }
  if (options.progress) {
    co.progress = [this, &options](const CaptureStats& s) {
      options.progress(health(s, options.capture.output, true));
    };
  }
  return co;
}

InstrumentHealth Instrument::health(const CaptureStats& stats, const std::filesystem::path& output,
                                    bool poll_lasers) {
  InstrumentHealth h{stats, source_->describe(), output, std::nullopt, std::nullopt, source_->camera_state()};
  if (lasers_) {
    LaserHealth l;
    l.devices = lasers_->devices();
    if (poll_lasers) l.status = lasers_->status();
    const std::lock_guard lock(mutex_);
    l.on = lasers_on_;
    l.events = events_.size();
    l.off_confirmed = off_confirmed_;
    l.error = laser_error_;
    h.laser = std::move(l);
  }
  if (odometry_)
    h.odometry = OdometryFeedHealth{odometry_->describe(), odometry_->health(), monotonic_now_ns()};
  return h;
}

void Instrument::write_device_files(const std::filesystem::path& dataset, CaptureStats& stats) {
  const auto keep_error = [&stats](const std::string& message) {
    if (stats.error.empty()) stats.error = message;
  };
  if (lasers_) {
    try {
      const std::lock_guard lock(mutex_);
      if (!laser_error_.empty()) keep_error(laser_error_);
      write_lasers_json(dataset, lasers_->devices(), events_, off_confirmed_, laser_error_);
    } catch (const Error& e) {
      keep_error(e.what());
    }
  }
  if (odometry_) {
    try {
      write_frame_poses(dataset, poses_);
    } catch (const Error& e) {
      keep_error(e.what());
    }
  }
}

void Instrument::finish() {
  const std::lock_guard lock(mutex_);
  events_.clear();
  off_confirmed_ = true;
  laser_error_.clear();
  poses_.clear();
  stop_.store(false);
}

InstrumentHealth Instrument::capture(const InstrumentOptions& options) {
  const CaptureOptions co = compose(options);
  recording_ = false;
  if (odometry_ && !odometry_->wait_ready(options.odometry_wait) && options.warning) {
    options.warning(fmt::format("no synchronised odometry from {} yet; frames are flagged until it comes",
                                odometry_->describe()));
  }
  CaptureStats stats;
  try {
    stats = run_capture(*source_, co);
  } catch (...) {
    if (take_lasers_on()) log(false, lasers_->emergency_off(), "exit");
    if (recording_) write_device_files(co.output, stats);
    finish();
    throw;
  }
  write_device_files(co.output, stats);
  InstrumentHealth h = health(stats, co.output, false);
  finish();
  return h;
}

}  // namespace omniprof
