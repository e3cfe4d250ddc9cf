// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The virtual sensor as a FrameSource (`sim:SCENE?frames=N&rate=FPS&seed=S&...`):
// frames rendered into a small pool of reused buffers, optionally paced live.
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

#include "omniprof/core/frame_source.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

namespace omniprof {

struct SimSourceOptions {
  double rate = 0;           ///< frames per second, paced on the host clock; 0: as fast as rendering goes
  int buffers = 4;           ///< frames that may be held by the consumer at once
  ExposureSetting exposure;  ///< of the first frames; exposure_us 0: the scene's reference exposure
};

class SimSource final : public FrameSource, private FrameBufferOwner, private ExposureActuator {
 public:
  SimSource(SimulationConfig config, SimSourceOptions options = {});
  ~SimSource() override;  ///< every Frame handed out must be gone before

  const SensorConfig& sensor() const override { return sensor_.sensor(); }
  void start() override;
  void stop() noexcept override;
  FetchResult next(std::chrono::milliseconds timeout) override;
  SourceCounters counters() const override;
  std::string describe() const override;
  /// The simulated robot's trajectory (VirtualSensor::odometry()).
  std::span<const PoseSample> odometry() const override { return odometry_; }
  /// The virtual camera's exposure: frames rendered after a change take it (no frame in flight).
  ExposureActuator* exposure_actuator() override { return this; }

  const VirtualSensor& virtual_sensor() const { return sensor_; }

 private:
  void release(void* buffer) noexcept override;
  ExposureLimits exposure_limits() const override { return sensor_.exposure_limits(); }
  ExposureSetting apply_exposure(const ExposureSetting& wanted) override {
    return sensor_.set_exposure(wanted);
  }

  VirtualSensor sensor_;
  std::vector<PoseSample> odometry_;
  SimSourceOptions options_;
  std::vector<std::vector<std::uint8_t>> buffers_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  std::vector<std::uint8_t*> free_;
  std::size_t next_ = 0;
  bool started_ = false;
  std::chrono::steady_clock::time_point start_time_;
  SourceCounters counters_;
};

/// Builds a SimulationConfig from a `sim:` URI's scene and options: frames, seed,
/// config (a scene JSON file), bit_depth, read_noise, line_sigma, line_peak
/// (and rate, buffers, exposure_us, gain_db for the source). Throws ConfigError naming a bad option.
SimulationConfig simulation_config_from_options(const std::string& scene, const SourceOptions& options);

/// Registers the `sim:` scheme with open_source(). Idempotent.
void register_sim_source();

}  // namespace omniprof
