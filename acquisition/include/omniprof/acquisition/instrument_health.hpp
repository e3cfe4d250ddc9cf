// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What an Instrument reports during and after a capture: the recording's counters and the
// state of its lasers and odometry. `omniprof capture --json` prints health_json(), Python's
// Instrument.capture() returns it as a dict (docs/capture.md lists the keys).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "omniprof/acquisition/capture_session.hpp"
#include "omniprof/acquisition/laser_switch.hpp"
#include "omniprof/acquisition/pose_feed.hpp"

namespace omniprof {

struct LaserHealth {
  std::vector<LaserDevice> devices;
  LaserSwitchStatus status;   ///< read when the report was made (progress reports only)
  bool on = false;            ///< switched on and not yet switched off at the end of acquisition
  std::size_t events = 0;     ///< switches logged (lasers.json)
  bool off_confirmed = true;  ///< the last switch off was confirmed by every laser
  std::string error;          ///< why the lasers did not confirm off, empty otherwise
};

struct OdometryFeedHealth {
  std::string source;  ///< PoseFeed::describe()
  PoseFeedHealth feed;
  std::int64_t at_ns = 0;  ///< host monotonic time of the report (for rates and ages)
};

struct InstrumentHealth {
  CaptureStats capture;
  std::string source;  ///< FrameSource::describe()
  std::filesystem::path output;
  std::optional<LaserHealth> laser;
  std::optional<OdometryFeedHealth> odometry;
  CameraState camera;  ///< FrameSource::camera_state() when the report was made
};

/// Frames per second over the capture (first to last frame); 0 below two frames.
double capture_fps(const CaptureStats& stats);
/// The report as one JSON object (the keys of `omniprof capture --json`, docs/capture.md).
std::string health_json(const InstrumentHealth& health);

}  // namespace omniprof
