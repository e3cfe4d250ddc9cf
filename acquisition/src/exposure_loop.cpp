// SPDX-License-Identifier: BSD-3-Clause
#include "exposure_loop.hpp"

#include <chrono>

#include "omniprof/core/errors.hpp"

namespace omniprof::detail {

ExposureLoop::ExposureLoop(const ExposureControlConfig& config, ExposureActuator* actuator,
                           const std::string& source)
    : config_(config), actuator_(actuator) {
  validate(config_);
  if (config_.mode == ExposureMode::Off) return;
  if (actuator_ == nullptr) {
    throw ConfigError("exposure", std::string(to_string(config_.mode)) +
                                      " needs a source whose exposure can be set; " + source +
                                      " has a fixed exposure");
  }
  const ExposureLimits limits = actuator_->exposure_limits();
  if (config_.mode == ExposureMode::Multiple) {
    cycle_ = exposure_cycle(config_, limits);
    apply({cycle_.front(), config_.min_gain_db});
  }
}

void ExposureLoop::measured(const Profile& profile, int full_scale) {
  if (config_.mode != ExposureMode::Auto) return;
  // A frame taken while the setting changed (exposure unknown), or with packets missing
  // (a dark gap in the line), counts as measured but tells the loop nothing.
  const bool known = profile.frame.exposure_us > 0 && profile.frame.status == FrameStatus::Ok;
  const LineMeasure m = known ? measure_line(profile, full_scale, config_, scratch_) : LineMeasure{};
  {
    const std::lock_guard lock(mutex_);
    if (known) {
      latest_ = m;
      latest_taken_ = {profile.frame.exposure_us, profile.frame.gain_db};
      ++fresh_;
    }
    ++measures_;
  }
  measured_cv_.notify_one();
}

void ExposureLoop::before_frame(std::uint64_t taken, const ExposureSetting& last, std::size_t max_lag,
                                const std::atomic<bool>* stop) {
  if (config_.mode == ExposureMode::Multiple) {
    const double next = cycle_[taken % cycle_.size()];
    if (next != applied().exposure_us) apply({next, config_.min_gain_db});
    return;
  }
  if (config_.mode != ExposureMode::Auto || taken == 0) return;
  if (!controller_) {
    controller_.emplace(config_, actuator_->exposure_limits(), last);
    wanted_ = last;
    // A start outside the configured range is corrected at once.
    if (controller_->current().exposure_us != last.exposure_us) apply(controller_->current());
  }
  LineMeasure m;
  ExposureSetting on;
  {
    std::unique_lock lock(mutex_);
    if (max_lag > 0) {
      measured_cv_.wait_for(lock, std::chrono::milliseconds(100), [&] {
        return measures_ + max_lag >= taken || (stop != nullptr && stop->load());
      });
    }
    if (fresh_ == used_) return;
    used_ = fresh_;
    m = latest_;
    on = latest_taken_;
  }
  const ExposureSetting next = controller_->update(m, on);
  searching_ = controller_->searching();
  // Compared with what was asked for, not with the read-back: a camera that quantises
  // would otherwise be sent the same wish every frame.
  if (next.exposure_us != wanted_.exposure_us || next.gain_db != wanted_.gain_db) apply(next);
}

void ExposureLoop::apply(const ExposureSetting& wanted) {
  wanted_ = wanted;
  const ExposureSetting accepted = actuator_->apply_exposure(wanted);
  const std::lock_guard lock(mutex_);
  applied_ = accepted;
}

ExposureSetting ExposureLoop::applied() const {
  const std::lock_guard lock(mutex_);
  return applied_;
}

bool ExposureLoop::searching() const { return searching_.load(); }

}  // namespace omniprof::detail
