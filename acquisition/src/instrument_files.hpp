// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Instrument's parts of the dataset (docs/formats.md): lasers.json, frame_poses.csv and
// the odometry.csv of the poses the frames got.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "omniprof/acquisition/laser_switch.hpp"
#include "omniprof/acquisition/pose_feed.hpp"

namespace omniprof {

/// The lasers as lasers.json and the health report list them.
nlohmann::json laser_devices_json(std::span<const LaserDevice> devices);
/// lasers.json: the lasers and every switch. IoError when it cannot be written.
void write_lasers_json(const std::filesystem::path& dataset, std::span<const LaserDevice> devices,
                       std::span<const LaserEvent> events, bool off_confirmed, const std::string& error);
/// frame_poses.csv (every frame's match) and odometry.csv (the matched frames' poses at their
/// device timestamps; none without a match). IoError when they cannot be written.
void write_frame_poses(const std::filesystem::path& dataset, std::span<const FramePoseRecord> records);

}  // namespace omniprof
