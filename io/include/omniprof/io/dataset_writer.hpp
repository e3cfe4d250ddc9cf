// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Writes a docs/formats.md dataset: sensor.json, frames.csv, frames/ (or
// frames.raw) and odometry.csv. At any moment every file is consistent up to the
// last complete frame: an image is renamed into place before its frames.csv row
// is written and flushed.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "omniprof/core/frame.hpp"
#include "omniprof/core/image_format.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/io/raw_frames.hpp"

namespace omniprof {

struct DatasetWriterOptions {
  ImageFormat format = ImageFormat::Png;
  int png_compression = 1;  ///< 0-9; 1 is several times faster than the default for little gain
  /// Replace an existing dataset in the folder, the whole folder (every file of the old
  /// one goes: frame_poses.csv, truth.json, clouds...); without it such a folder is
  /// refused. The folder is emptied when the writer opens (StagedFolder writes beside
  /// and swaps at the end instead).
  bool overwrite = false;
  /// frames.csv gets the columns exposure_us (the third) and gain_db: what each frame was
  /// taken with (FrameInfo). Readers take datasets with or without them.
  bool exposure_columns = false;
};

/// True when `dir` already holds frames of a dataset (frames.csv, frames.raw, frames/).
bool holds_dataset(const std::filesystem::path& dir);

class DatasetWriter {
 public:
  /// Creates the folder and writes sensor.json. Throws IoError (unwritable), ConfigError.
  /// With `overwrite`, an old dataset in the folder is moved beside it (.NAME.replaced-PID)
  /// and removed by close(); it is put back only when the new one cannot be created.
  DatasetWriter(std::filesystem::path dir, const SensorConfig& sensor, DatasetWriterOptions options = {});
  ~DatasetWriter();  ///< closes; never throws
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  /// Appends one frame. Its size must be the sensor's and, when sensor.json states
  /// camera.bit_depth, so must its bit depth (ConfigError otherwise). Throws IoError.
  void write_frame(const FrameView& view, const FrameInfo& info);
  /// Writes odometry.csv (atomically) from samples with strictly increasing times.
  void write_odometry(std::span<const PoseSample> samples);
  /// Flushes and closes; throws IoError. Idempotent.
  void close();

  std::uint64_t frames_written() const { return frames_; }
  /// Where the last frame's pixels are in frames.raw (RawPixelReader), for the raw format
  /// once a frame is written; nullopt otherwise.
  std::optional<std::uint64_t> last_raw_offset() const;
  /// The raw container's path (meaningful for the raw format).
  std::filesystem::path raw_path() const { return dir_ / "frames.raw"; }
  const std::filesystem::path& path() const { return dir_; }
  const SensorConfig& sensor() const { return sensor_; }

 private:
  std::filesystem::path dir_;
  SensorConfig sensor_;
  DatasetWriterOptions options_;
  std::FILE* csv_ = nullptr;
  std::unique_ptr<RawFrameWriter> raw_;
  std::vector<unsigned char> encoded_;  // reused encoder output
  std::uint64_t frames_ = 0;
  std::filesystem::path replaced_;  // the dataset --overwrite replaces, until close()

  void set_aside_old_dataset();
  void create_files();
  void settle_old_dataset(bool put_back) noexcept;
};

}  // namespace omniprof
