// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The capture's exposure loop (docs/capture.md, "Exposure control"): the processing thread
// reports each profile's line measure, the capture thread turns the latest one into the
// next setting through the source's ExposureActuator (auto), or steps through the cycle
// of exposures (multiple).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "omniprof/core/exposure_controller.hpp"

namespace omniprof::detail {

class ExposureLoop {
 public:
  /// ConfigError when the mode needs an actuator the source lacks.
  ExposureLoop(const ExposureControlConfig& config, ExposureActuator* actuator, const std::string& source);

  /// Processing thread, after each extraction (auto only measures).
  void measured(const Profile& profile, int full_scale);

  /// Capture thread, before taking the next frame, `taken` frames taken so far, the last
  /// with `last` (auto starts from the first frame's setting): applies the next setting.
  /// In auto, while more than `max_lag` frames wait for their measure, waits for one (up
  /// to 100 ms; a stop request ends the wait). DeviceError when the source refuses.
  void before_frame(std::uint64_t taken, const ExposureSetting& last, std::size_t max_lag,
                    const std::atomic<bool>* stop);

  /// What the source last accepted (zero before anything was applied).
  ExposureSetting applied() const;
  bool searching() const;
  ExposureMode mode() const { return config_.mode; }
  std::size_t cycle_size() const { return cycle_.size(); }

 private:
  void apply(const ExposureSetting& wanted);

  ExposureControlConfig config_;
  ExposureActuator* actuator_;
  std::vector<double> cycle_;
  std::optional<ExposureController> controller_;
  std::vector<float> scratch_;  // processing thread only
  mutable std::mutex mutex_;
  std::condition_variable measured_cv_;
  std::uint64_t measures_ = 0;  // profiles measured so far
  std::uint64_t fresh_ = 0;     // of those, of frames whose exposure is known
  std::uint64_t used_ = 0;      // fresh measures the controller has seen
  LineMeasure latest_;
  ExposureSetting latest_taken_;
  ExposureSetting applied_;
  ExposureSetting wanted_;  // capture thread only
  std::atomic<bool> searching_{false};
};

}  // namespace omniprof::detail
