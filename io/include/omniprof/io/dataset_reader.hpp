// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reads a docs/formats.md dataset (frames/ images or the frames.raw container)
// and replays it as a FrameSource (`replay:DATASET`).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "omniprof/core/frame_source.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/io/raw_frames.hpp"

namespace omniprof {

struct DatasetReaderOptions {
  /// Sensor file to use instead of DATASET/sensor.json.
  std::optional<std::filesystem::path> sensor;
  /// A sensor already loaded (shipped to a cluster worker once); wins over `sensor`.
  std::optional<SensorConfig> sensor_config;
  /// T_world_base samples to use instead of DATASET/odometry.csv.
  std::optional<std::vector<PoseSample>> odometry;
};

/// Decoding scratch memory: the file bytes and the decoded pixels, kept across
/// frames so that steady-state reading does not allocate.
class DecodeBuffer {
 public:
  DecodeBuffer();
  ~DecodeBuffer();
  DecodeBuffer(const DecodeBuffer&) = delete;
  DecodeBuffer& operator=(const DecodeBuffer&) = delete;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

class DatasetReader final : public FrameSource, private FrameBufferOwner {
 public:
  /// Indexes the dataset. Throws IoError (missing folder or sensor file),
  /// ConfigError (bad sensor file), FormatError (bad frames.csv or odometry.csv
  /// naming file and line, no frames at all).
  explicit DatasetReader(std::filesystem::path dir, DatasetReaderOptions options = {});
  ~DatasetReader() override;

  const std::filesystem::path& path() const { return dir_; }
  /// Number of frames.
  std::size_t size() const { return infos_.size(); }
  const FrameInfo& info(std::size_t k) const { return infos_[k]; }
  /// The file frame k comes from (an image, or frames.raw).
  std::filesystem::path frame_file(std::size_t k) const;
  /// T_world_base samples from odometry.csv; empty when the dataset has none.
  std::span<const PoseSample> odometry() const override { return odometry_; }
  bool raw_container() const { return raw_ != nullptr; }
  /// True for a frame the live odometry did not match during capture (frame_poses.csv,
  /// docs/formats.md): it has no pose, whatever odometry.csv interpolates around it.
  bool pose_flagged(std::size_t k) const { return !pose_flagged_.empty() && pose_flagged_[k]; }
  /// Images in frames/ beyond the last frames.csv row (a recording cut between
  /// an image and its row), or the damaged tail of frames.raw in bytes.
  std::uint64_t ignored_tail() const { return ignored_tail_; }

  /// Decodes frame k into `buffer` and checks it against the sensor file (size,
  /// bit depth). Safe to call from several threads with distinct buffers. Throws
  /// FormatError naming the file for a corrupt, truncated or mismatching image.
  FrameView read(std::size_t k, DecodeBuffer& buffer) const;

  // FrameSource: frames in order, once.
  const SensorConfig& sensor() const override { return sensor_; }
  void start() override {}
  void stop() noexcept override {}
  FetchResult next(std::chrono::milliseconds timeout) override;
  SourceCounters counters() const override { return counters_; }
  std::string describe() const override { return "replay:" + dir_.string(); }
  std::optional<std::filesystem::path> input_folder() const override { return dir_; }

 private:
  void release(void* buffer) noexcept override;
  void read_frame_poses();

  std::filesystem::path dir_;
  SensorConfig sensor_;
  std::vector<FrameInfo> infos_;
  std::vector<int> bit_depths_;                // recorded significant bits, per frame
  std::vector<std::filesystem::path> images_;  // empty for the raw layout
  std::unique_ptr<RawFrameReader> raw_;
  std::vector<PoseSample> odometry_;
  std::vector<bool> pose_flagged_;  // empty without frame_poses.csv
  std::uint64_t ignored_tail_ = 0;

  std::size_t cursor_ = 0;
  SourceCounters counters_;
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<DecodeBuffer>> pool_;  // every buffer ever made
  std::vector<DecodeBuffer*> free_;
};

/// Registers `replay:` with open_source().
void register_replay_source();

}  // namespace omniprof
