// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The instrument's health as the live view shows it (channel /omniprof/status, JSON).
// docs/live.md says what each counter means.
#include <cstdint>
#include <optional>
#include <string>

namespace omniprof {

struct LiveStatus {
  std::string source;             ///< what is being served ("replay:/data/run1")
  double fps = 0;                 ///< frames per second over the last interval
  std::uint64_t frames = 0;       ///< frames taken from the source
  std::uint64_t dropped = 0;      ///< frames the source never delivered
  std::uint64_t incomplete = 0;   ///< frames with missing data
  std::uint64_t queue_depth = 0;  ///< frames waiting for extraction
  int rays_with_peak = 0;         ///< of the latest profile
  int rays_in_fan = 0;
  double saturated_share = 0;         ///< saturated peaks / peaks, latest profile
  std::optional<double> exposure_us;  ///< camera exposure when known
  std::string laser = "unknown";      ///< "on", "off" or "unknown"
  bool camera_lost = false;
  bool odometry_lost = false;
  std::optional<double> odometry_lag_s;  ///< how far odometry trails the frames
  std::optional<double> disk_mb_s;       ///< recording rate
  std::optional<double> disk_free_gb;    ///< free space where the dataset is written
  std::optional<double> camera_temperature_c;
  std::uint64_t cloud_points = 0;  ///< points in the published world cloud
};

/// The JSON text of one status message, and the JSON Schema of the channel.
std::string to_json_text(const LiveStatus& status);
const std::string& live_status_schema();

}  // namespace omniprof
