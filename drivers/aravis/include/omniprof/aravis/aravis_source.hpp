// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A FrameSource over an Aravis 0.8 camera (GigE Vision or USB3 Vision). Frames point
// straight into the stream's buffers; dropping a Frame pushes its buffer back.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "omniprof/aravis/aravis_config.hpp"
#include "omniprof/core/frame_source.hpp"

namespace omniprof {

class FrameIndexer;

/// How one output line of the camera is driven (GenICam SFNC digital IO control).
struct OutputLineDrive {
  std::string line;         ///< LineSelector entry, "Line2"
  std::string source;       ///< LineSource entry: "ExposureActive", "Off", "UserOutput1"...
  std::string user_output;  ///< UserOutputSelector entry to set with UserOutputValue; empty: none
  bool user_value = false;  ///< UserOutputValue of `user_output`
  bool operator==(const OutputLineDrive&) const = default;
};

/// What the camera says it is (DeviceModelName, DeviceSerialNumber or DeviceID, DeviceFirmwareVersion).
struct CameraIdentity {
  std::string vendor;
  std::string model;
  std::string serial;
  std::string firmware;
};

class AravisSource final : public FrameSource, private FrameBufferOwner, private ExposureActuator {
 public:
  /// Opens the camera and applies `config`; throws DeviceError when it cannot be opened and
  /// ConfigError (keyed by the GenICam feature) when a setting is missing or refused.
  explicit AravisSource(AravisConfig config);
  ~AravisSource() override;
  AravisSource(const AravisSource&) = delete;
  AravisSource& operator=(const AravisSource&) = delete;

  const SensorConfig& sensor() const override { return sensor_; }
  void start() override;
  void stop() noexcept override;
  /// Frame, Timeout, or Lost while the camera is away (each call then tries to reconnect
  /// once its back-off has passed, which can take up to a discovery timeout).
  FetchResult next(std::chrono::milliseconds timeout) override;
  SourceCounters counters() const override;
  std::string describe() const override;
  /// Exposure, gain and DeviceTemperature read from the camera; empty while it is lost.
  CameraState camera_state() const override;
  /// ExposureTime and Gain (taken as dB) through Aravis, read back; the longest exposure is
  /// capped by the free-run frame period. Call from the thread that calls next().
  ExposureActuator* exposure_actuator() override { return this; }

  /// The settings as the camera accepted them (read back after writing).
  const AravisConfig& applied() const { return applied_; }
  /// Every loss so far, in order.
  std::vector<SourceGap> gaps() const;
  /// Fires TriggerSoftware once (software trigger mode); throws DeviceError on failure.
  void software_trigger();

  /// Drives an output line (LineMode=Output, LineSource, and the user output's value), reads
  /// every feature back (ConfigError keyed by the feature when refused) and remembers the
  /// drive: a reconnection after a loss reapplies it. Safe from any thread; DeviceLostError
  /// while the camera is away (the drive still takes effect on reconnection).
  void drive_output_line(const OutputLineDrive& drive);
  /// The line's LineSource (and `user_output`'s value) as the camera reports them now.
  OutputLineDrive read_output_line(const std::string& line, const std::string& user_output);
  /// The LineSource entries the camera offers for `line` (ConfigError when it has no such line).
  std::vector<std::string> line_sources(const std::string& line);
  CameraIdentity identity();

  struct Device;  ///< Aravis camera, stream and buffers of one connection

 private:
  void release(void* buffer) noexcept override;
  ExposureLimits exposure_limits() const override;
  ExposureSetting apply_exposure(const ExposureSetting& wanted) override;
  void connect();
  /// Reapplies the line drives, queues the buffers and makes `dev` the connection.
  void publish(std::unique_ptr<Device> dev, const AravisConfig& applied);
  void disconnect() noexcept;
  FetchResult handle_loss(std::chrono::milliseconds timeout);
  FetchResult deliver(void* arv_buffer);

  AravisConfig requested_;
  AravisConfig applied_;
  SensorConfig sensor_;
  std::unique_ptr<Device> device_;
  mutable std::mutex mutex_;  // guards device_ against release() from other threads
  // Serialises GenICam control between the acquisition thread (trigger, start/stop,
  // reconnection) and output-line drives from any thread (a laser switched off by a
  // signal watcher); taken before mutex_.
  mutable std::mutex control_mutex_;
  std::vector<OutputLineDrive> line_drives_;  // reapplied after every reconnection
  std::atomic<bool> lost_{false};
  bool started_ = false;
  std::uint64_t generation_ = 0;  // connection number; buffers of an older one are freed, not requeued
  std::int64_t next_reconnect_ns_ = 0;
  std::chrono::milliseconds backoff_{0};
  std::int64_t next_trigger_ns_ = 0;
  // Frames arriving (host time) before `changed_ns` were taken with `before`, from
  // `settled_ns` on with `now`; in between (a frame exposed, read out or in transit while the
  // setting changed) the exposure is unknown, 0.
  struct ExposureLabel {
    std::int64_t changed_ns = 0;
    std::int64_t settled_ns = 0;
    ExposureSetting now;
    ExposureSetting before;
  } exposure_label_;
  ExposureLimits exposure_limits_;
  std::unique_ptr<FrameIndexer> indexer_;  // device frame ids -> frame indices
  bool first_after_connect_ = true;
  SourceCounters counters_;  // this source's own counts (completed, incomplete, dropped, reconnects)
  SourceCounters closed_;    // transport counts of connections already torn down
  std::vector<SourceGap> gaps_;

  class UnpackPool;
  std::unique_ptr<UnpackPool> unpack_;
};

/// Registers the `aravis:` scheme with open_source(). Call it once before opening URIs
/// (static libraries drop self-registering objects nobody references).
void register_aravis_source();

}  // namespace omniprof
