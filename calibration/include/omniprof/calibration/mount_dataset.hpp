// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `omniprof calibrate mount`: a dataset's frames extracted, posed by its odometry and
// handed to MountCalibrator; the sensor file with the new mount (docs/reconstruction.md).
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "omniprof/calibration/mount_calibrator.hpp"
#include "omniprof/core/frame_range.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

struct MountDatasetOptions {
  std::filesystem::path dataset;
  std::optional<std::filesystem::path> sensor;  ///< the starting mount; unset: the dataset's sensor file
  std::optional<FrameRange> frames;             ///< only these frames
  int point_stride = 8;                         ///< every n-th point of a profile is used
  int threads = 0;                              ///< extraction threads (0: one per core)
  const std::atomic<bool>* stop = nullptr;      ///< ends the extraction or the solve with Interrupted
  std::function<void(std::size_t profiles)> calibrating;  ///< called once the solve begins
  MountCalibrationOptions calibration;
};

struct MountDatasetResult {
  MountCalibration calibration;
  SensorConfig sensor;     ///< the starting sensor file with the estimated mount
  std::size_t frames = 0;  ///< profiles used
};

/// Throws ConfigError/IoError/FormatError for bad input, named (a starting mount that is
/// not finite or not rigid: "mount.translation", "mount.rotation"), and CalibrationError
/// when the drive cannot calibrate the mount (MountCalibrator::calibrate).
MountDatasetResult calibrate_mount_dataset(const MountDatasetOptions& options);

/// The report of `omniprof calibrate mount --json` without "output", as JSON text
/// (docs/reconstruction.md).
std::string mount_calibration_json(const MountCalibration& calibration);

}  // namespace omniprof
