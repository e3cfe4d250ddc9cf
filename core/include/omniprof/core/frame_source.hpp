// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The one pull-based source interface: camera, virtual sensor and dataset replay
// all hand out frames through next(timeout).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "omniprof/core/exposure.hpp"
#include "omniprof/core/frame.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

enum class FetchStatus : std::uint8_t {
  Frame,        ///< `frame` holds the next frame
  Timeout,      ///< nothing arrived within the timeout; call again
  EndOfStream,  ///< a finite source (replay, a fixed number of simulated frames) is done
  Lost,         ///< the device went away; the source is reconnecting, call again
};

struct FetchResult {
  FetchStatus status = FetchStatus::Timeout;
  Frame frame;
};

/// Counters of the data path, cumulative since open.
struct SourceCounters {
  std::uint64_t completed = 0;        ///< frames delivered complete
  std::uint64_t incomplete = 0;       ///< delivered with missing data
  std::uint64_t missing_packets = 0;  ///< packets the transport never got
  std::uint64_t underruns = 0;        ///< frames lost because no buffer was free
  std::uint64_t dropped = 0;          ///< frames the source knows it never delivered (index gaps)
  std::uint64_t reconnects = 0;       ///< successful recoveries after a loss
};

/// A stretch without frames because the source lost its device (FetchStatus::Lost): from the
/// loss to the first frame after it. Sources and the capture session both record these.
struct SourceGap {
  std::int64_t lost_host_ns = 0;     ///< monotonic_now_ns() when the loss was noticed
  std::int64_t resumed_host_ns = 0;  ///< when frames resumed; 0 while still lost (or it ended lost)
  std::uint64_t last_index = 0;      ///< index of the last frame delivered before the loss
  std::uint64_t next_index = 0;      ///< index of the first frame after it
};

/// What a camera reports about itself besides frames; empty where it reports nothing.
struct CameraState {
  std::optional<double> exposure_us;    ///< as the camera has it now
  std::optional<double> gain;           ///< in the camera's unit (usually dB)
  std::optional<double> temperature_c;  ///< DeviceTemperature, where the camera has one
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  /// The sensor file of this source (dataset's, camera config's, simulation's).
  virtual const SensorConfig& sensor() const = 0;
  /// Starts acquisition; idempotent.
  virtual void start() = 0;
  /// Stops acquisition; idempotent, never throws. Frames already handed out stay valid.
  virtual void stop() noexcept = 0;
  /// Waits up to `timeout` for the next frame.
  virtual FetchResult next(std::chrono::milliseconds timeout) = 0;
  virtual SourceCounters counters() const = 0;
  /// The camera's settings and condition now; may ask the device, so call it about once a
  /// second (progress reports), not per frame. Sources without a camera report nothing.
  virtual CameraState camera_state() const { return {}; }
  /// Human-readable description ("replay:/data/run1", "aravis:127.0.0.1").
  virtual std::string describe() const = 0;
  /// The folder the source reads its frames from (a replayed dataset), which nothing may
  /// write into while it is read; empty for cameras and the simulation.
  virtual std::optional<std::filesystem::path> input_folder() const { return std::nullopt; }
  /// T_world_base samples the source itself has for its frames (device clock): the
  /// simulation's trajectory, a replayed dataset's odometry.csv. Empty for a camera, whose
  /// odometry comes from a live link. Valid while the source lives.
  virtual std::span<const PoseSample> odometry() const { return {}; }
  /// The source's exposure control, or nullptr when its exposure is fixed (a replay).
  virtual ExposureActuator* exposure_actuator() { return nullptr; }

  /// Range-for over frames until EndOfStream; Timeout and Lost are waited through.
  class Iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = Frame;
    using difference_type = std::ptrdiff_t;
    Iterator() = default;
    explicit Iterator(FrameSource* source) : source_(source) { advance(); }
    Frame& operator*() { return current_; }
    Iterator& operator++() {
      advance();
      return *this;
    }
    bool operator==(const Iterator& other) const { return source_ == other.source_; }

   private:
    void advance();
    FrameSource* source_ = nullptr;
    Frame current_;
  };
  Iterator begin() {
    start();
    return Iterator(this);
  }
  Iterator end() { return Iterator(); }
};

/// Options common to every URI: `key=value` pairs after '?' in the URI land here too.
using SourceOptions = std::map<std::string, std::string>;

/// Opens `scheme:rest[?key=value&...]`. Schemes are registered by the components that
/// implement them, by call: register_replay_source() (io), register_sim_source() (sim),
/// register_aravis_source() (aravis); a program registers the ones it links.
std::unique_ptr<FrameSource> open_source(const std::string& uri, const SourceOptions& options = {});

using SourceFactory =
    std::function<std::unique_ptr<FrameSource>(const std::string& rest, const SourceOptions&)>;
/// Makes `scheme:` openable by open_source(). Returns true (for static registration).
bool register_source_scheme(const std::string& scheme, SourceFactory factory);

}  // namespace omniprof
